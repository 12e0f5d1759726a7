"""Loading a controller module (contract 1) by path, or the shipped ones by name.

A controller module is Python code and is run as such: load only files you trust.
"""

from __future__ import annotations

import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from primitives import TERMINALS
from simulator.errors import SimulationError
from simulator.senses import KNOWN_SENSES

SHIPPED_DIR = Path(__file__).parent / "controllers"
SHIPPED = {
    "handcoded": SHIPPED_DIR / "handcoded.py",
    "handcoded-unit": SHIPPED_DIR / "handcoded_unit.py",
}
_loaded = 0


@dataclass(frozen=True)
class LoadedController:
    name: str
    terminals: tuple[str, ...]
    module: ModuleType

    def __call__(self, s: object, rows: int) -> np.ndarray:
        """The desired velocities, checked: (rows, 3) floats, or a SimulationError."""
        try:
            out = self.module.control(s)  # run_trials ignores numpy's float warnings
        except Exception as exc:  # the controller is foreign code: report, never crash
            raise SimulationError(
                f"controller {self.name}: raised {type(exc).__name__}: {exc}"
            ) from exc
        got = np.shape(out) if isinstance(out, np.ndarray | list | tuple) else type(out).__name__
        if got != (rows, 3):
            raise SimulationError(
                f"controller {self.name}: returned shape {got} expected ({rows}, 3)"
            )
        try:
            return np.asarray(out, dtype=float)
        except (TypeError, ValueError) as exc:
            raise SimulationError(f"controller {self.name}: returned non-numbers: {exc}") from None


def load_controller(name_or_path: str | Path) -> LoadedController:
    """A controller module by path, or ``handcoded`` / ``handcoded-unit`` (SPEC §7)."""
    text = str(name_or_path)
    path = SHIPPED.get(text, Path(text))
    if not path.is_file():
        raise SimulationError(
            f"controller {text}: expected a controller module (.py) or one of "
            f"{', '.join(SHIPPED)}; no such file"
        )
    module = _import(path, text)
    if not callable(getattr(module, "control", None)):
        raise SimulationError(f"controller {text}: expected a function control(s); none defined")
    return LoadedController(text, _terminals(module, text), module)


def _import(path: Path, label: str) -> ModuleType:
    global _loaded
    _loaded += 1
    spec = importlib.util.spec_from_file_location(f"_swarm_controller_{_loaded}", path)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as exc:
        raise SimulationError(
            f"controller {label}: loading the module raised {type(exc).__name__}: {exc}"
        ) from None
    finally:
        sys.modules.pop(spec.name, None)
    return module


def _terminals(module: ModuleType, label: str) -> tuple[str, ...]:
    names = getattr(module, "TERMINALS", None)
    if names is None:
        return tuple(TERMINALS)  # contract 1: every GP terminal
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
