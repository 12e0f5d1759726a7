"""The controllers ``gp compare`` flies, each resolved to what simulate is given.

A controller is named by an s-expression file (converted by the real ``convert`` program),
a controller module (``.py``), a run directory (its ``best.py``, else ``best.sexpr``) or
a controller simulate ships: ``handcoded`` or ``handcoded-unit`` (the thesis's hand-coded
controller, literal or with unit urges; docs/model.md §8). Every module flown is kept in the
output's ``controllers/`` directory as ``LABEL.py``, so a report holds what it judged.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from gp.errors import GPError
from gp.experiments.compare import Contender
from gp.programs import program_path

SHIPPED = ("handcoded", "handcoded-unit")  # simulate's own controllers, by name


def resolve_controllers(
    specs: tuple[str, ...], labels: tuple[str, ...], workdir: Path, speeds: dict[str, float]
) -> tuple[Contender, ...]:
    """Each named controller as a module simulate can fly, labelled, with its max speed."""
    if len(labels) > len(specs):
        raise GPError(f"--label: {len(labels)} labels for {len(specs)} controllers")
    names = [*labels, *(_default_label(s) for s in specs[len(labels) :])]
    for label in names:
        if not label or "/" in label or label.startswith("."):
            raise GPError(f"controller label {label!r}: expected a plain name")
    if len(set(names)) < len(names):
        raise GPError(f"controller labels must differ, got {', '.join(names)}; give --label")
    workdir.mkdir(parents=True, exist_ok=True)
    return tuple(
        Contender(label, _module(spec, workdir / f"{label}.py"), spec, speeds.get(label))
        for spec, label in zip(specs, names, strict=True)
    )


def _default_label(spec: str) -> str:
    path = Path(spec)
    return path.name if path.is_dir() else path.stem


def _module(spec: str, module: Path) -> str:
    """What simulate flies: a shipped name, or ``spec`` copied or converted to ``module``."""
    path = Path(spec)
    if spec in SHIPPED and not path.exists():
        return spec
    if path.is_dir():
        path = _best_of_run(path, spec)
    if not path.is_file():
        raise GPError(
            f"controller {spec}: no such file or directory; expected an s-expression file, "
            f"a controller module (.py), a run directory or one of {', '.join(SHIPPED)}"
        )
    if path.suffix == ".py":
        shutil.copyfile(path, module)
    else:
        _convert(path, module)
    return str(module)


def _best_of_run(run: Path, spec: str) -> Path:
    for best in (run / "best.py", run / "best.sexpr"):
        if best.is_file():
            return best
    raise GPError(f"controller {spec}: a run directory needs best.py or best.sexpr; it has neither")


def _convert(source: Path, module: Path) -> None:
    done = subprocess.run(
        [program_path("convert"), str(source), "-o", str(module)], capture_output=True, text=True
    )
    if done.returncode != 0:
        message = done.stderr.strip().removeprefix("Error: ")
        raise GPError(f"controller {source}: convert failed: {message}")
