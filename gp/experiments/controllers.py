"""The controllers ``gp compare`` flies, each resolved to what simulate is given.

A controller is named by an s-expression file (converted by the real ``convert`` program),
a controller module (``.py``), a run directory or a controller simulate ships:
``handcoded`` or ``handcoded-unit`` (the thesis's hand-coded controller, literal or with
unit urges; docs/model.md §8). Every module flown is kept in the output's ``controllers/``
directory as ``LABEL.py``, so a report holds what it judged.

A run directory flies its champion (:mod:`gp.evaluation.champion`: ``champion.py``, else
``champion.sexpr``) when it has one, else its best of run (``best.py``, else
``best.sexpr``; runs made before champions); the comparison says which (``from_run``).
Its best of run is asked for by naming the file, ``RUN/best.py``: a program file of a run
directory (one holding params.toml) is still known as the run's, its roles included.

A controller's maximum speed is keyed to the controller, never to its label (relabelling
the hand-coded controller must not change how fast it flies): a configurations file's
``[max_speed]`` names controllers as the command line names them (``handcoded``, a path),
and ``--max-speed NAME=V`` takes that name or the label. A key that names no controller of
the comparison is refused (a file may also name a shipped controller it does not fly).

A controller of several trees flies a swarm of roles: ``--roles NAME=15,5`` (by name or
label, as ``--max-speed``) says how many vehicles fly each tree; a run directory of several
trees brings its own (its params.toml's ``roles``) unless told otherwise.
"""

from __future__ import annotations

import dataclasses
import subprocess
from pathlib import Path

from gp.errors import GPError
from gp.evaluation.programs import program_path
from gp.experiments.compare import Contender
from gp.params import load_file
from primitives.atomic_write import write_atomically
from primitives.individual import TreeHeaderError, tree_spans

# simulate's, by name (simulator/loading.py's SHIPPED, which gp may not import), with the
# roles each flies: only handcoded-guard's two teams (docs/model.md §8) are several
SHIPPED_ROLES = {
    "handcoded": 1,
    "handcoded-unit": 1,
    "handcoded-recon": 1,
    "handcoded-unit-recon": 1,
    "handcoded-guard": 2,
}
SHIPPED = tuple(SHIPPED_ROLES)
CHAMPION, BEST_OF_RUN = "champion", "best of run"
# what a run directory may fly, first choice first: a module over its s-expression
RUN_PROGRAMS = {
    "champion.py": CHAMPION,
    "champion.sexpr": CHAMPION,
    "best.py": BEST_OF_RUN,
    "best.sexpr": BEST_OF_RUN,
}


def resolve_controllers(
    specs: tuple[str, ...],
    labels: tuple[str, ...],
    workdir: Path,
    speeds: dict[str, float],
    roles: dict[str, tuple[int, ...]] | None = None,
) -> tuple[Contender, ...]:
    """Each named controller as a module simulate can fly, labelled, with its max speed
    (``speeds`` keyed by label: speeds_by_controller) and roles (``roles`` keyed by the
    controller as named in ``specs``)."""
    names = controller_labels(specs, labels)
    roles = roles or {}
    _make(workdir)
    return tuple(
        Contender(
            label, module_for(spec, workdir / f"{label}.py"), spec, speeds.get(label),
            checked_roles(spec, roles.get(spec, run_roles(spec))), run_program(spec)[1],
        )
        for spec, label in zip(specs, names, strict=True)
    )  # fmt: skip


def run_program(spec: str) -> tuple[Path, str]:
    """The file a controller named ``spec`` flies and, when it is a run's program, which
    (CHAMPION or BEST_OF_RUN; else ""): a run directory's first of RUN_PROGRAMS, a file
    itself. GPError for a run directory with none of them."""
    path = Path(spec)
    if path.is_dir():
        for name, which in RUN_PROGRAMS.items():
            if (path / name).is_file():
                return path / name, which
        raise GPError(
            f"controller {spec}: a run directory needs champion.py, champion.sexpr, best.py "
            "or best.sexpr; it has none of them"
        )
    return path, RUN_PROGRAMS.get(path.name, "") if _run_directory(path.parent) else ""


def _run_directory(path: Path) -> bool:
    return (path / "params.toml").is_file()


def flown_lines(contenders: tuple[Contender, ...]) -> list[str]:
    """What each controller of a run directory flies, for the command line to say; for a
    champion, how to ask for the best of run instead."""
    lines = []
    for c in contenders:
        if c.from_run:
            run = Path(c.source) if Path(c.source).is_dir() else Path(c.source).parent
            best = next((run / n for n in ("best.py", "best.sexpr") if (run / n).is_file()), None)
            other = ""
            if (
                c.from_run == CHAMPION
                and best
                and not _same_bytes(best, run / f"champion{best.suffix}")
            ):
                other = f" (its best of run: give {best})"  # a multirun's best is its champion
            lines.append(f"{c.label} flies the {c.from_run} of the run {run}{other}")
    return lines


def _same_bytes(a: Path, b: Path) -> bool:
    return b.is_file() and a.read_bytes() == b.read_bytes()


def checked_roles(spec: str, roles: tuple[int, ...]) -> tuple[int, ...]:
    """``roles``, refused unless one count per tree where the trees can be counted (an
    s-expression file, the s-expression of the program a run directory flies); modules are
    simulate's to check."""
    path = Path(spec)
    source = run_program(spec)[0].with_suffix(".sexpr") if path.is_dir() else path
    if source.suffix == ".py" or not source.is_file():
        return roles
    try:
        trees = len(tree_spans(source.read_text(encoding="utf-8-sig")))
    except (OSError, UnicodeDecodeError, TreeHeaderError):
        return roles  # convert has said, or will say, what is wrong with it
    if trees > 1 and len(roles) != trees:
        given = f"got --roles {','.join(map(str, roles))}" if roles else "got none"
        raise GPError(
            f"controller {spec}: {trees} trees, flown by a swarm of roles: expected --roles "
            f"{spec}=N,N,... with {trees} vehicle counts (one per tree), {given}"
        )
    return roles  # one tree flies every role (which may still differ by kind)


def run_roles(spec: str) -> tuple[int, ...]:
    """A run directory's roles (its params.toml's), also for a program file of one; () for
    anything else."""
    path = Path(spec)
    run = path if path.is_dir() or not run_program(spec)[1] else path.parent
    params = run / "params.toml"
    if not params.is_file():
        return ()
    roles = load_file(params).get("roles", [])
    if not (isinstance(roles, list) and all(isinstance(k, int) for k in roles)):
        raise GPError(f"controller {spec}: params.toml roles: expected counts, got {roles!r}")
    return tuple(roles)


def roles_by_controller(
    specs: tuple[str, ...], labels: list[str], options: dict[str, tuple[int, ...]]
) -> dict[str, tuple[int, ...]]:
    """``--roles`` keyed by the controller's name in ``specs`` (given by name or label)."""
    roles: dict[str, tuple[int, ...]] = {}
    for key, counts in options.items():
        if key not in specs and key not in labels:
            raise GPError(
                f"--roles {key}={','.join(map(str, counts))}: {key!r} names no controller of "
                f"this comparison; expected one of {', '.join(specs)} or a label "
                f"({', '.join(labels)})"
            )
        roles[key if key in specs else specs[labels.index(key)]] = counts
    return roles


def keep_controllers(contenders: tuple[Contender, ...], workdir: Path) -> tuple[Contender, ...]:
    """``contenders`` with every module copied into ``workdir`` (the output's
    ``controllers/``) and flown from there; a shipped controller as it is."""
    _make(workdir)
    return tuple(_kept(c, workdir) for c in contenders)


def _kept(contender: Contender, workdir: Path) -> Contender:
    """``contender`` flown from ``workdir``, the module files it loads beside it too."""
    if contender.path == contender.source and contender.path in SHIPPED:
        return contender
    copies = {}
    for path in (contender.path, *contender.parts):
        copies[path] = workdir / Path(path).name
        write_atomically(copies[path], Path(path).read_bytes())
    parts = tuple(str(copies[path]) for path in contender.parts)
    return dataclasses.replace(contender, path=str(copies[contender.path]), parts=parts)


def _make(workdir: Path) -> None:
    try:
        workdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise GPError(f"cannot make {workdir}: {exc.strerror}") from None


def controller_labels(specs: tuple[str, ...], labels: tuple[str, ...]) -> list[str]:
    """The label of each controller: ``labels`` in order (one for each controller, or none),
    else file stems and run names."""
    if labels and len(labels) != len(specs):
        raise GPError(
            f"--label: expected one label for each of the {len(specs)} controllers (or "
            f"none), got {len(labels)}"
        )
    names = list(labels) if labels else [_default_label(s) for s in specs]
    for label in names:
        if not label or "/" in label or label.startswith("."):
            raise GPError(f"controller label {label!r}: expected a plain name")
    if len(set(names)) < len(names):
        raise GPError(f"controller labels must differ, got {', '.join(names)}; give --label")
    return names


def speeds_by_controller(
    specs: tuple[str, ...],
    labels: list[str],
    from_file: dict[str, float],
    from_options: dict[str, float],
) -> dict[str, float]:
    """Each controller's maximum speed, keyed by its label: the configurations file's (keyed
    by name: every controller of that name), then the options' (by name, or by label: that
    one alone, so that one controller may fly at two speeds under two labels); unknown keys
    refused."""
    known = ", ".join(specs)
    speeds: dict[str, float] = {}
    for key, speed in from_file.items():
        if key in specs:
            speeds |= {
                label: speed for spec, label in zip(specs, labels, strict=True) if spec == key
            }
        elif key not in SHIPPED:
            raise GPError(
                f"[max_speed]: {key!r} names no controller of this comparison ({known}) and "
                f"no shipped controller ({', '.join(SHIPPED)})"
            )
    for key, speed in from_options.items():
        if key not in specs and key not in labels:
            raise GPError(
                f"--max-speed {key}={speed:g}: {key!r} names no controller of this comparison; "
                f"expected one of {known} or a label ({', '.join(labels)})"
            )
        if key in specs:
            speeds |= {
                label: speed for spec, label in zip(specs, labels, strict=True) if spec == key
            }
    for key, speed in from_options.items():
        if key in labels:
            speeds[key] = speed
    return speeds


def _default_label(spec: str) -> str:
    path = Path(spec)
    return path.name if path.is_dir() else path.stem


def module_for(spec: str, module: Path) -> str:
    """What simulate flies: a shipped name, or ``spec`` copied or converted to ``module``."""
    path = Path(spec)
    if spec in SHIPPED and not path.exists():
        return spec
    path = run_program(spec)[0]
    if not path.is_file():
        raise GPError(
            f"controller {spec}: no such file or directory; expected an s-expression file, "
            f"a controller module (.py), a run directory or one of {', '.join(SHIPPED)}"
        )
    if path.suffix == ".py":
        try:
            write_atomically(module, path.read_bytes())
        except OSError as exc:
            why = f"cannot copy it to {module}: {exc.strerror}"
            raise GPError(f"controller {spec}: {why}") from None
    else:
        _convert(path, module)
    return str(module)


def _convert(source: Path, module: Path) -> None:
    done = subprocess.run(
        [program_path("convert"), str(source), "-o", str(module)], capture_output=True, text=True
    )
    if done.returncode != 0:
        message = done.stderr.strip().removeprefix("Error: ")
        raise GPError(f"controller {source}: convert failed: {message}")
