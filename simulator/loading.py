"""Loading a controller (contract 1): a module by path, a run directory's champion.py (else
its best.py), or the shipped ones by name; and calling it so that foreign code cannot break
the simulator.

A controller module is Python code and is run as such: load only files you trust. What it
prints goes to stderr (:func:`controller_output_to_stderr`), an exception, ``sys.exit`` or
``os._exit`` inside it is a :class:`SimulationError`, and what ``control(s)`` returns is checked for
type and shape before numpy converts it. A process the controller forks is its own, not a
simulator: its exits are real, and it ends wherever it comes back into simulate
(:func:`_forks_end_here`).
"""

from __future__ import annotations

import contextlib
import importlib.util
import numbers
import os
import shlex
import sys
import threading
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from primitives import SWARM_TERMINALS
from primitives.individual import MAX_TREES as MAX_ROLES
from simulator.errors import SimulationError
from simulator.guard_map import TEAMS
from simulator.senses import KNOWN_SENSES

SHIPPED_DIR = Path(__file__).parent / "controllers"
SHIPPED = {
    "handcoded": SHIPPED_DIR / "handcoded.py",
    "handcoded-unit": SHIPPED_DIR / "handcoded_unit.py",
    "handcoded-recon": SHIPPED_DIR / "handcoded_recon.py",
    "handcoded-unit-recon": SHIPPED_DIR / "handcoded_unit_recon.py",
    "handcoded-guard": SHIPPED_DIR / "handcoded_guard.py",  # a guard mission's two teams
}
# what a gp evolve run directory flies, first first: its champion, the run's result (when
# the run chose one), else its best of run
RUN_MODULES = ("champion.py", "best.py")
ACCEPTED = (
    "a controller module (.py), a run directory (its champion.py, else its best.py) or one "
    f"of {', '.join(SHIPPED)}"
)
NUMERIC_KINDS = "biuf"  # numpy dtype kinds a velocity may have: bool, integers, floats
_loaded = 0
_real_exit = os._exit  # controller_output_to_stderr replaces os._exit while foreign code runs


@dataclass(frozen=True)
class LoadedController:
    name: str
    terminals: tuple[str, ...]
    module: ModuleType
    roles: int = 1  # programs, one per role: a module of several defines ROLES, control(s, role)

    def __call__(self, s: object, rows: int, row_role: np.ndarray | None = None) -> np.ndarray:
        """The desired velocities, checked: (rows, 3) floats, or a SimulationError. A
        controller of several roles is asked once per role; each row keeps the answer of
        its role (``row_role``)."""
        if self.roles == 1:
            return self._ask(s, rows, ())
        assert row_role is not None, "a controller of roles needs each row's role"
        out = np.empty((rows, 3))
        for role in range(self.roles):
            mine = row_role == role
            out[mine] = self._ask(s, rows, (role,))[mine]
        return out

    def _ask(self, s: object, rows: int, role: tuple[int, ...]) -> np.ndarray:
        try:
            with _forks_end_here(f"controller {self.name}"):
                out = self.module.control(s, *role)  # run_trials ignores numpy's float warnings
        except (Exception, SystemExit) as exc:  # foreign code: report, never crash or exit
            raise SimulationError(f"controller {self.name}: {_raised(exc)}") from None
        which = f" role {role[0]}" if role else ""
        return velocities(out, rows, f"controller {self.name}{which}")


def velocities(out: object, rows: int, where: str) -> np.ndarray:
    """``out`` as a (rows, 3) float array, refused unless it is one already (an array of
    numbers of that shape) or a list or tuple of ``rows`` rows of 3 numbers."""
    if isinstance(out, np.ndarray):
        if out.shape != (rows, 3):
            raise SimulationError(f"{where}: returned shape {out.shape} expected ({rows}, 3)")
        if out.dtype.kind not in NUMERIC_KINDS:
            raise SimulationError(f"{where}: returned an array of {out.dtype}, expected numbers")
        return np.asarray(out, dtype=float)
    if not isinstance(out, list | tuple):
        raise SimulationError(
            f"{where}: returned {type(out).__name__}, expected an array of shape ({rows}, 3)"
        )
    if len(out) != rows:
        raise SimulationError(f"{where}: returned {len(out)} rows, expected ({rows}, 3)")
    for i, row in enumerate(out):
        if not _three_numbers(row):
            raise SimulationError(f"{where}: returned row {i} {_short(row)}, expected 3 numbers")
    return np.asarray(out, dtype=float)


def _three_numbers(row: object) -> bool:
    if isinstance(row, np.ndarray):
        return row.shape == (3,) and row.dtype.kind in NUMERIC_KINDS
    return (
        isinstance(row, list | tuple)
        and len(row) == 3
        and all(isinstance(x, numbers.Real) for x in row)
    )


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class _HardExit(SystemExit):
    """A controller's os._exit(code), turned into an exception that can be reported."""


def _raised(exc: BaseException) -> str:
    if isinstance(exc, _HardExit):
        return f"called os._exit({exc.code!r}); a controller must return, not exit"
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r}); a controller must return, not exit"
    return f"raised {type(exc).__name__}: {exc}"


@contextlib.contextmanager
def controller_output_to_stderr() -> Iterator[None]:
    """While foreign code runs, what it prints goes to stderr, never into the output, and
    an os._exit of the main thread is an exception: the process would end at once, with
    nothing written and exit 0 for os._exit(0). Other threads (the lifeline that ends a
    server with its parent) and processes the controller forked exit as ever."""
    real_exit, main, simulator = os._exit, threading.main_thread(), os.getpid()

    def exit_of_main_thread(code: int) -> None:
        if threading.current_thread() is main and os.getpid() == simulator:
            raise _HardExit(code)
        real_exit(code)

    os._exit = exit_of_main_thread  # type: ignore[assignment]
    try:
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        os._exit = real_exit


@contextlib.contextmanager
def _forks_end_here(label: str) -> Iterator[None]:
    """Foreign code runs inside: a process it forked that comes back out (a return, an
    exception, sys.exit) ends here at once, as os._exit does. Else it would fly on beside
    the simulator, print its errors and results, and run the simulator's clean-up."""
    simulator = os.getpid()
    try:
        yield
    except BaseException as exc:
        if os.getpid() != simulator:
            _end_fork(label, exc)
        raise
    if os.getpid() != simulator:
        _real_exit(0)


def _end_fork(label: str, exc: BaseException) -> None:
    """End a forked process that left the controller with ``exc``, as Python would have
    ended it (sys.exit's code; an exception's one line, exit 1), but without clean-up."""
    if isinstance(exc, SystemExit) and (exc.code is None or isinstance(exc.code, int)):
        _real_exit(exc.code or 0)
    what = f"exited: {exc.code}" if isinstance(exc, SystemExit) else _raised(exc)
    stderr = sys.__stderr__  # the process's own: a capture (a --serve request's) is no one's
    if stderr is not None:
        with contextlib.suppress(OSError, ValueError):
            stderr.write(f"{label}: a process it forked {what}\n")
            stderr.flush()
    _real_exit(1)


def load_controller(name_or_path: str | Path) -> LoadedController:
    """A controller module by path, a run directory's ``champion.py`` (else its
    ``best.py``), or a shipped controller by name, one of SHIPPED (docs/model.md §8)."""
    text = str(name_or_path)
    path = module_path(text)
    module = _import(path, text)
    if not callable(getattr(module, "control", None)):
        raise SimulationError(f"controller {text}: expected a function control(s); none defined")
    return LoadedController(text, _terminals(module, text), module, _roles(module, text))


def module_path(text: str) -> Path:
    """The module file that ``text`` names; a SimulationError saying what is accepted."""
    if text in SHIPPED:
        return SHIPPED[text]
    path = Path(text)
    if path.suffix == ".sexpr":
        module = shlex.quote(str(path.with_suffix(".py")))
        raise SimulationError(
            f"controller {text}: an s-expression, not a controller module; convert it first: "
            f"convert {shlex.quote(text)} -o {module}"
        )
    if path.is_dir():
        for name in RUN_MODULES:
            if (path / name).is_file():
                return path / name
        raise SimulationError(f"controller {text}: {_no_run_module(path)}")
    if not path.is_file() or path.suffix != ".py":
        why = "no such file" if not path.exists() else "not a .py file"
        raise SimulationError(f"controller {text}: expected {ACCEPTED}; {why}")
    return path


def run_note(text: str) -> str | None:
    """A line for stderr when ``text`` is a run directory flown by its champion: which it
    flies and how to ask for its best of run (the words of gp compare's); None otherwise."""
    run = Path(text)
    if text in SHIPPED or not run.is_dir() or module_path(text).name != RUN_MODULES[0]:
        return None
    best = run / RUN_MODULES[1]
    other = (
        f" (its best of run: give {best})"  # a multirun's best.py may be its champion itself
        if best.is_file() and best.read_bytes() != (run / RUN_MODULES[0]).read_bytes()
        else ""
    )
    return f"simulate flies the champion of the run {run}{other}"


def _no_run_module(path: Path) -> str:
    """Why the directory ``path`` has no module to fly, and what is expected: a
    coevolution run never writes one, a gp evolve run writes them as it finishes."""
    shown = shlex.quote(str(path))
    if (path / "params.toml").is_file() and all((path / team).is_dir() for team in TEAMS):
        map_name, roles = _coevolution_settings(path)
        sexpr = shlex.quote(str(path / "champion.sexpr"))
        module = shlex.quote(str(path / RUN_MODULES[0]))
        chosen = ":" if (path / "champion.sexpr").is_file() else "; once it has finished,"
        return (
            f"a coevolution run (gp coevolve's) has no module to fly{chosen} judge its "
            f"champions with gp compare {shown} --opponent handcoded-guard --config {map_name}, "
            f"or fly both with convert {sexpr} -o {module}, then simulate {shown} --map "
            f"{map_name} --set roles={roles}"
        )
    if (path / "params.toml").is_file():
        return (
            f"a run directory flies its {' or '.join(RUN_MODULES)}, and it has neither (a run "
            "writes them when it finishes)"
        )
    return (
        f"expected {ACCEPTED}; got a directory with no run in it (no params.toml, "
        f"{' or '.join(RUN_MODULES)})"
    )


def _coevolution_settings(path: Path) -> tuple[str, str]:
    """A coevolution run's map and roles, as its params.toml gives them, for a message
    (MAP and R,G where it does not)."""
    try:
        values = tomllib.loads((path / "params.toml").read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        values = {}
    map_name, roles = values.get("map"), values.get("roles")
    shown_map = shlex.quote(map_name) if isinstance(map_name, str) else "MAP"
    if not (isinstance(roles, list) and roles and all(type(k) is int for k in roles)):
        return shown_map, "R,G"
    return shown_map, ",".join(map(str, roles))


def _import(path: Path, label: str) -> ModuleType:
    global _loaded
    _loaded += 1
    spec = importlib.util.spec_from_file_location(f"_swarm_controller_{_loaded}", path)
    if spec is None or spec.loader is None:
        raise SimulationError(f"controller {label}: expected {ACCEPTED}; cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    try:
        with controller_output_to_stderr(), _forks_end_here(f"controller {label}"):
            spec.loader.exec_module(module)
    except (Exception, SystemExit) as exc:
        raise SimulationError(f"controller {label}: loading the module {_raised(exc)}") from None
    finally:
        sys.modules.pop(spec.name, None)
    return module


def _roles(module: ModuleType, label: str) -> int:
    """ROLES, the number of programs a module of several roles holds (1 without it)."""
    roles = getattr(module, "ROLES", 1)
    if isinstance(roles, bool) or not isinstance(roles, int) or not 1 <= roles <= MAX_ROLES:
        raise SimulationError(
            f"controller {label}: ROLES: expected a number of roles 1 … {MAX_ROLES}, got {roles!r}"
        )
    programs = getattr(module, "PROGRAMS", None)
    if isinstance(programs, tuple | list) and len(programs) != roles:
        raise SimulationError(
            f"controller {label}: PROGRAMS: expected one program per role ({roles}), "
            f"got {len(programs)}"
        )
    return roles


def _terminals(module: ModuleType, label: str) -> tuple[str, ...]:
    names = getattr(module, "TERMINALS", None)
    if names is None:
        return SWARM_TERMINALS  # contract 1: every GP terminal (of a swarm of one role)
    if not isinstance(names, tuple | list) or not all(isinstance(n, str) for n in names):
        raise SimulationError(
            f"controller {label}: TERMINALS: expected a tuple of names, got {names!r}"
        )
    unknown = [n for n in names if n not in KNOWN_SENSES]
    if unknown:
        raise SimulationError(
            f"controller {label}: TERMINALS: unknown sensor {unknown[0]!r}; expected among "
            f"{', '.join(KNOWN_SENSES)}"
        )
    return tuple(dict.fromkeys(names))
