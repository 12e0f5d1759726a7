"""What ``gp report`` says of a coevolution run (``gp coevolve``): each side's progress,
its failures, the champions once the master tournament has chosen them."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from gp.engine.opponents import SIDES
from gp.errors import GPError
from gp.run.coevolve_dir import CoRunDir
from gp.run.guide import run_status


def coevolution_lines(run: CoRunDir) -> list[str]:
    """The report's lines; fitness.png (both sides' curves) is redrawn by the caller."""
    params = run.params()
    lines = [f"coevolution run {run.path}: {_status(run)}"]
    for name, side in zip(SIDES, run.sides, strict=True):
        rows = _rows(side.csv)
        total = (params.evaluations + 1 - SIDES.index(name)) // 2
        generation = len(rows) // params.population
        line = f"{name}: evaluations {len(rows)} of {total} (generation {generation})"
        if rows:
            line += f", best {float(rows[-1]['best_so_far']):.6g}, mean "
            line += f"{float(rows[-1]['population_mean']):.6g}"
        failed = side.failure_count()
        lines.append(line + f", failures {failed}" + (f" (see {side.failures})" if failed else ""))
    return lines + _champions(run)


def _status(run: CoRunDir) -> str:
    return run_status(run.lock, run.summary, "coevolve", run.path)


def _rows(path: Path) -> list[dict[str, str]]:
    try:
        with open(path, newline="") as handle:
            return list(csv.DictReader(handle))
    except OSError as exc:
        raise GPError(f"cannot read {path}: {exc.strerror}") from None


def _champions(run: CoRunDir) -> list[str]:
    if not run.summary.is_file():
        return []
    try:
        sides = json.loads(run.summary.read_text())["sides"]
        lines = [
            f"{name}' champion: generation {sides[name]['champion_generation']}, mean "
            f"{sides[name]['champion_master_fitness']:.6g} over the master tournament "
            f"({run.path / 'master.png'})"
            for name in SIDES
        ]
        if (run.path / "ciao.png").is_file():  # runs finished before the curves have none
            lines.append(f"against ancestral opponents (CIAO): {run.path / 'ciao.png'}")
        return lines
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise GPError(f"cannot read {run.summary}: {exc}") from None
