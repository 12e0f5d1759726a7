"""The aggregate of a multirun's finished runs (see :mod:`gp.experiments.multirun`).

``runs.csv`` (one row per run, from its ``summary.json``, the validated fitness of its best
on fresh trials included when the run validated it), ``aggregate.json`` and
``report.md`` (best-of-run fitness across runs: mean, sample std, median, best, worst),
``progress.png`` (best so far against evaluations, every run and their mean) and the best
of all runs as ``best.sexpr`` and ``best.py``.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import TYPE_CHECKING

from gp.experiments import charts
from gp.experiments.report import num
from gp.experiments.stats import describe
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text

if TYPE_CHECKING:
    from gp.experiments.multirun_plan import Run

RUN_FIELDS = (
    "run", "seed", "best_fitness", "validated_fitness", "best_evaluation", "best_depth",
    "best_size", "evaluations", "failures", "wall_seconds", "directory",
)  # fmt: skip


def best_so_far(run: Run) -> tuple[list[int], list[float]]:
    """A run's evaluations and best-so-far fitness, from its evolution.csv."""
    with open(run.path / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return [int(r["evaluation"]) for r in rows], [float(r["best_so_far"]) for r in rows]


def aggregate(multidir: Path, runs: list[Run]) -> dict:
    """runs.csv, aggregate.json, report.md, progress.png and the best of all runs."""
    rows = [_run_row(run, multidir) for run in runs]
    best = min(rows, key=lambda row: (row["best_fitness"], row["run"]))
    spread = describe([row["best_fitness"] for row in rows])
    result = {"runs": len(rows), "best_of_run_fitness": vars(spread), "best_run": best}
    result["evaluations"] = sum(row["evaluations"] or 0 for row in rows)
    result["failures"] = sum(row["failures"] or 0 for row in rows)
    write_atomically(multidir / "runs.csv", csv_text(RUN_FIELDS, rows))
    write_atomically(multidir / "aggregate.json", json.dumps(result, indent=2) + "\n")
    write_atomically(multidir / "report.md", _markdown(result, rows))
    curves = {run.index: best_so_far(run) for run in runs}
    write_atomically(multidir / "progress.png", charts.runs_chart(curves))
    _copy_best(next(run for run in runs if run.index == best["run"]), multidir)
    return result


def _run_row(run: Run, multidir: Path) -> dict:
    summary = run.summary()
    row = {"run": run.index, "seed": run.seed, "directory": str(run.path.relative_to(multidir))}
    return row | {key: summary.get(key) for key in RUN_FIELDS if key not in row}


def _copy_best(run: Run, multidir: Path) -> None:
    for name in ("best.sexpr", "best.py"):
        if (run.path / name).is_file():
            write_atomically(multidir / name, (run.path / name).read_bytes())


def _markdown(result: dict, rows: list[dict]) -> str:
    spread, best = result["best_of_run_fitness"], result["best_run"]
    lines = [f"# {result['runs']} independent runs", ""]
    lines += ["Run r has the seed S + r. Best-of-run fitness across runs (sample std, n − 1):", ""]
    lines += ["| mean | std | median | best (min) | worst (max) |", "|---|---|---|---|---|"]
    cells = (spread[k] for k in ("mean", "std", "median", "min", "max"))
    lines += ["| " + " | ".join(num(c) for c in cells) + " |", ""]
    lines += [f"The best of all: run {best['run']} (seed {best['seed']}), fitness "]
    lines[-1] += f"{num(best['best_fitness'])} at evaluation {best['best_evaluation']}; "
    lines[-1] += "copied as best.sexpr and best.py.\n"
    lines += [
        "| run | seed | best fitness | validated (fresh trials) | found at | depth | size |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['run']} | {r['seed']} | {num(r['best_fitness'])} | {num(r['validated_fitness'])} "
        f"| {r['best_evaluation']} | {r['best_depth']} | {r['best_size']} |"
        for r in rows
    ]
    return "\n".join(lines) + "\n"
