"""The aggregate of a multirun's finished runs (see :mod:`gp.experiments.multirun`).

``runs.csv`` (one row per run, from its ``summary.json``: its best of run, that best's
validated fitness on fresh trials and its champion's fitness, size and rank where the run
has them), ``aggregate.json`` and ``report.md`` (the runs' judged fitness across runs:
mean, sample std, median, best, worst), ``progress.png`` (best so far against evaluations,
every run and their mean) and the best of all runs as ``best.sexpr`` and ``best.py``.

A run is judged by its champion's fitness (:mod:`gp.evaluation.champion`) when every run
has one, else by its best of run's validated fitness when every run has one, else by its
best of run's in-run fitness (runs made before champions or validation). The champion and
the validated best are means on the same fresh trials; the in-run best is the lowest of
many noisy draws, and flatters. The best of all runs is the run with the lowest judged
figure; judged by champions, its champion is the multirun's best.sexpr and best.py (and
also champion.sexpr and champion.py, so that ``gp compare`` of the multirun says so).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import TYPE_CHECKING

from gp.experiments.report import num
from gp.experiments.stats import describe
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text

if TYPE_CHECKING:
    from gp.experiments.multirun_plan import Run

RUN_FIELDS = (
    "run", "seed", "best_fitness", "validated_fitness", "champion_fitness", "champion_size",
    "champion_rank", "best_evaluation", "best_depth", "best_size", "evaluations", "failures",
    "wall_seconds", "directory",
)  # fmt: skip

# The figures a run may be judged by, first choice first, each with the one sentence the
# report gives it.
JUDGES = {
    "champion_fitness": (
        "Each run is judged by its champion: the best, on fresh trials, of the run's best "
        "distinct programs, its fitness the mean on the run's validation trials "
        "(summary.json's champion_fitness)."
    ),
    "validated_fitness": (
        "Each run is judged by its best of run's validated fitness, the mean on the run's "
        "fresh validation trials (not every run has a champion)."
    ),
    "best_fitness": (
        "Each run is judged by its best of run's in-run fitness, the lowest of the run's "
        "noisy evaluations and so optimistic (not every run has a champion or was validated)."
    ),
}
TITLES = {
    "champion_fitness": "champion fitness",
    "validated_fitness": "validated best-of-run fitness",
    "best_fitness": "best-of-run fitness",
}
CHAMPION_FILES = ("champion.sexpr", "champion.py")
BEST_FILES = ("best.sexpr", "best.py")


def best_so_far(run: Run) -> tuple[list[int], list[float]]:
    """A run's evaluations and best-so-far fitness, from its evolution.csv."""
    with open(run.path / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return [int(r["evaluation"]) for r in rows], [float(r["best_so_far"]) for r in rows]


def judged_by(rows: list[dict]) -> str:
    """The figure every run is judged by: the first of JUDGES that every row has."""
    every = (key for key in JUDGES if all(row.get(key) is not None for row in rows))
    return next(every, "best_fitness")


def aggregate(multidir: Path, runs: list[Run]) -> dict:
    """runs.csv, aggregate.json, report.md, progress.png and the best of all runs."""
    summaries = {run.index: run.summary() for run in runs}
    rows = [_run_row(run, summaries[run.index], multidir) for run in runs]
    judge = judged_by(rows)
    best = min(rows, key=lambda row: (row[judge], row["run"]))
    result = {"runs": len(rows), "judged_by": judge}
    result["judged_fitness"] = vars(describe([row[judge] for row in rows]))
    result["best_of_run_fitness"] = vars(describe([row["best_fitness"] for row in rows]))
    result["best_run"] = best
    result["evaluations"] = sum(row["evaluations"] or 0 for row in rows)
    result["failures"] = sum(row["failures"] or 0 for row in rows)
    write_atomically(multidir / "runs.csv", csv_text(RUN_FIELDS, rows))
    write_atomically(multidir / "aggregate.json", json.dumps(result, indent=2) + "\n")
    write_atomically(multidir / "report.md", _markdown(result, rows, summaries))
    curves = {run.index: best_so_far(run) for run in runs}
    from gp.experiments import charts  # matplotlib is slow to import: only to draw

    write_atomically(multidir / "progress.png", charts.runs_chart(curves))
    _copy_best(next(run for run in runs if run.index == best["run"]), multidir, judge)
    return result


def _run_row(run: Run, summary: dict, multidir: Path) -> dict:
    row = {"run": run.index, "seed": run.seed, "directory": str(run.path.relative_to(multidir))}
    return row | {key: summary.get(key) for key in RUN_FIELDS if key not in row}


def _copy_best(run: Run, multidir: Path, judge: str) -> None:
    """The best run's champion as best.* and champion.* when judged by champions, else its
    best of run as best.* (and no champion.* left from an earlier aggregate)."""
    champion = judge == "champion_fitness"
    sources = CHAMPION_FILES if champion else BEST_FILES
    for source, name in zip(sources, BEST_FILES, strict=True):
        if (run.path / source).is_file():
            write_atomically(multidir / name, (run.path / source).read_bytes())
    for name in CHAMPION_FILES:
        if champion and (run.path / name).is_file():
            write_atomically(multidir / name, (run.path / name).read_bytes())
        elif not champion:
            (multidir / name).unlink(missing_ok=True)


def _markdown(result: dict, rows: list[dict], summaries: dict[int, dict]) -> str:
    judge, spread = result["judged_by"], result["judged_fitness"]
    lines = [f"# {result['runs']} independent runs", "", JUDGES[judge], ""]
    lines += [f"Run r has the seed S + r. The runs' {TITLES[judge]} (sample std, n − 1):", ""]
    lines += ["| mean | std | median | best (min) | worst (max) |", "|---|---|---|---|---|"]
    cells = (spread[k] for k in ("mean", "std", "median", "min", "max"))
    lines += ["| " + " | ".join(num(c) for c in cells) + " |", ""]
    lines += [_best_line(judge, result["best_run"]), ""]
    lines += _failed_champions(rows, summaries)
    return "\n".join(lines + _runs_table(rows, summaries)) + "\n"


def _best_line(judge: str, best: dict) -> str:
    line = f"The best of all: run {best['run']} (seed {best['seed']}), {TITLES[judge]} "
    if judge == "champion_fitness":
        rank, size = best["champion_rank"], best["champion_size"]
        return line + (
            f"{num(best['champion_fitness'])} (rank {rank} of the run's best programs by "
            f"in-run fitness, size {size}); its champion copied as best.sexpr and best.py "
            "(and champion.sexpr, champion.py)."
        )
    found = f"found at evaluation {best['best_evaluation']}"
    return line + f"{num(best[judge])} ({found}); copied as best.sexpr and best.py."


def _failed_champions(rows: list[dict], summaries: dict[int, dict]) -> list[str]:
    """A line for each run whose champion could not be flown, with its reason."""
    failed = [
        f"Run {row['run']}'s champion could not be flown: {message}"
        for row in rows
        if (message := summaries[row["run"]].get("champion_failure"))
    ]
    return [line for text in failed for line in (text, "")]


def _runs_table(rows: list[dict], summaries: dict[int, dict]) -> list[str]:
    """One row per run; champion columns when a run chose a champion (or failed to)."""
    champions = any("champion_fitness" in summary for summary in summaries.values())
    header = "| run | seed | best fitness | validated (fresh trials) | found at | depth | size |"
    extra = " champion (same trials) | rank | champion size |" if champions else ""
    lines = [header + extra, "|---" * (7 + 3 * champions) + "|"]
    for r in rows:
        line = f"| {r['run']} | {r['seed']} | {num(r['best_fitness'])} | "
        line += f"{num(r['validated_fitness'])} | {r['best_evaluation']} | {r['best_depth']} | "
        line += f"{r['best_size']} |"
        if champions:
            line += f" {num(r['champion_fitness'])} | {_or_dash(r['champion_rank'])} | "
            line += f"{_or_dash(r['champion_size'])} |"
        lines.append(line)
    return lines


def _or_dash(value: object) -> str:
    return "—" if value is None else str(value)
