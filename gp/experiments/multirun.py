"""Many independent ``gp evolve`` runs and their aggregate.

Run r (r = 0 .. R − 1) of a multirun with base seed S has the seed S + r, so run 0 is the
very run ``gp evolve --seed S`` makes, and a multirun of R runs is the first R runs of any
larger one. Each run is a normal run directory ``run-RRR/`` made by the real ``gp evolve``
program; up to ``workers`` runs go at once, the workers shared out between them (a run's
results do not depend on its workers). The multirun directory then gets:

- ``runs.csv``: one row per run: seed, best-of-run fitness, where it was found, its size;
- ``aggregate.json`` and ``report.md``: best-of-run fitness across runs (mean, sample std,
  median, best, worst) and the best run;
- ``progress.png``: best-so-far fitness against evaluations for every run, with the mean;
- ``best.sexpr`` and ``best.py``: the best of all runs.
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import tomllib
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from gp.errors import GPError
from gp.experiments import charts
from gp.experiments.report import csv_text, num
from gp.experiments.stats import describe
from gp.params import Params
from gp.pool import program_path
from primitives.atomic_write import write_atomically
from primitives.progress import Progress

RUN_FIELDS = ("run", "seed", "best_fitness", "best_evaluation", "best_depth", "best_size")
RUN_FIELDS += ("failures", "wall_seconds", "directory")
POLL_SECONDS = 10.0  # how often progress is reported while runs go on


def run_seeds(base_seed: int, runs: int) -> list[int]:
    """The seed of every run: S + r."""
    return [base_seed + r for r in range(runs)]


def share_workers(workers: int, runs: int) -> tuple[int, int]:
    """(runs at once, workers per run): as many runs at once as workers allow, each >= 1."""
    at_once = max(1, min(workers, runs))
    return at_once, max(1, workers // at_once)


@dataclass(frozen=True)
class Run:
    """One run of a multirun: its number, seed and directory."""

    index: int
    seed: int
    path: Path

    @property
    def finished(self) -> bool:
        return (self.path / "summary.json").is_file()

    def summary(self) -> dict:
        return json.loads((self.path / "summary.json").read_text())


def plan_runs(multidir: Path, base_seed: int, runs: int) -> list[Run]:
    return [Run(r, s, multidir / f"run-{r:03d}") for r, s in enumerate(run_seeds(base_seed, runs))]


def evolve_args(run: Run, params_file: Path, workers: int) -> list[str]:
    """The ``gp evolve`` command line of ``run``: resumed if its directory was started."""
    gp = program_path("gp")
    if run.path.exists():
        return [gp, "evolve", "--resume", str(run.path), "--workers", str(workers), "--quiet"]
    args = [gp, "evolve", "--params", str(params_file), "--seed", str(run.seed)]
    return args + ["--workers", str(workers), "--out", str(run.path), "--quiet"]


def run_all(
    runs: list[Run],
    params_file: Path,
    workers: int,
    progress: TextIO | None = None,
    evaluations: int = 0,
) -> list[str]:
    """Run every unfinished run through ``gp evolve``; the failures' messages. Progress
    counts the ``evaluations`` of every run."""
    todo = [run for run in runs if not run.finished]
    at_once, per_run = share_workers(workers, len(todo))
    logs = params_file.parent / "logs"
    logs.mkdir(exist_ok=True)
    shown = None
    if progress is not None:
        total, done = len(runs) * evaluations, _evaluations_done(runs)
        shown = Progress(total, "evaluations", progress, done, prefix="multirun: ")
    with ThreadPoolExecutor(max_workers=at_once) as executor:
        futures = {executor.submit(_evolve, r, params_file, per_run, logs): r for r in todo}
        pending, failures = set(futures), []
        while pending:
            done, pending = wait(pending, timeout=POLL_SECONDS, return_when=FIRST_COMPLETED)
            failures += [f.result() for f in done if f.result()]
            if shown:
                finished = sum(run.finished for run in runs)
                shown.update(_evaluations_done(runs), f"{finished}/{len(runs)} runs finished")
    if shown:
        shown.close()
    return failures


def _evolve(run: Run, params_file: Path, workers: int, logs: Path) -> str:
    log = logs / f"{run.path.name}.log"
    with open(log, "a") as out:
        done = subprocess.run(evolve_args(run, params_file, workers), stdout=out, stderr=out)
    if done.returncode != 0 or not run.finished:
        return f"run {run.index} (seed {run.seed}) failed with exit {done.returncode}; see {log}"
    return ""


def _evaluations_done(runs: list[Run]) -> int:
    """Rows written to the runs' evolution.csv files so far."""
    return sum(_rows(run.path / "evolution.csv") for run in runs)


def _rows(path: Path) -> int:
    if not path.is_file():
        return 0
    with open(path) as handle:
        return max(0, sum(1 for _ in handle) - 1)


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
            shutil.copyfile(run.path / name, multidir / name)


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
        "| run | seed | best fitness | found at | depth | size |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['run']} | {r['seed']} | {num(r['best_fitness'])} | {r['best_evaluation']} "
        f"| {r['best_depth']} | {r['best_size']} |"
        for r in rows
    ]
    return "\n".join(lines) + "\n"


def multirun(
    multidir: Path,
    params_toml: str,
    base_seed: int,
    runs: int,
    workers: int,
    progress: TextIO | None = None,
) -> dict:
    """Set up (or go on with) ``multidir``, run every run, and aggregate the finished ones."""
    multidir.mkdir(parents=True, exist_ok=True)
    params_file = multidir / "params.toml"
    write_atomically(params_file, params_toml)
    plan = {"runs": runs, "base_seed": base_seed, "seeds": "run r has seed base_seed + r"}
    write_atomically(multidir / "multirun.json", json.dumps(plan, indent=2) + "\n")
    all_runs = plan_runs(multidir, base_seed, runs)
    evaluations = tomllib.loads(params_toml).get("evaluations", Params().evaluations)
    failures = run_all(all_runs, params_file, workers, progress, evaluations)
    finished = [run for run in all_runs if run.finished]
    if not finished:
        raise GPError("no run finished: " + "; ".join(failures))
    result = aggregate(multidir, finished)
    if failures:
        failed = f"{len(failures)} of {runs} runs failed (the others are aggregated): "
        raise GPError(failed + "; ".join(failures))
    return result
