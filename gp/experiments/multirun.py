"""Many independent ``gp evolve`` runs and their aggregate.

Run r (r = 0 .. R − 1) of a multirun with base seed S has the seed S + r, so run 0 is the
very run ``gp evolve --seed S`` makes, and a multirun of R runs is the first R runs of any
larger one. Each run is a normal run directory ``run-RRR/`` made by the real ``gp evolve``
program; up to ``workers`` runs go at once, the workers shared out between them (a run's
results do not depend on its workers). The finished runs are then aggregated
(:mod:`gp.experiments.multirun_aggregate`).

The multirun owns its runs: each ``gp evolve`` leads its own process group and is told
to die with the multirun (:mod:`primitives.lifeline`), even after ``kill -9`` of it; an
interrupted multirun stops them all (SIGTERM: each saves its checkpoint and closes its
servers). The multirun directory is locked for one multirun at a time, and a resume
refuses to start while any of its runs is still held by a process.

A run that ends unfinished (its scheduler lost, a failure) is reported with its log's
error line, and the multirun's message says how to go on with the runs that stopped;
each start of a run is appended to its log under a header, so a resume keeps the
earlier attempts' output.
"""

from __future__ import annotations

import csv
import json
import re
import time
import tomllib
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from gp.errors import GPError
from gp.evaluation.programs import command_name, program_path
from gp.experiments.multirun_aggregate import aggregate
from gp.experiments.multirun_children import Children
from gp.experiments.multirun_plan import Run, plan_runs
from gp.params import Params
from gp.run.rundir import MULTIRUN_PLAN
from primitives.atomic_write import write_atomically
from primitives.progress import Progress

POLL_SECONDS = 10.0  # how often progress is reported while runs go on
# gp.cluster.client's words; the reason after the address differs from run to run (logs keep it)
LOST_SCHEDULER = re.compile(r"lost the Dask scheduler at \S+")


def share_workers(workers: int, runs: int, cluster: bool = False) -> tuple[int, int]:
    """(runs at once, workers per run): as many runs at once as workers allow, each >= 1.
    On a cluster the workers are not split: each run may keep all of them busy, and the
    scheduler shares them out between the runs as they go."""
    at_once = max(1, min(workers, runs))
    return at_once, workers if cluster else max(1, workers // at_once)


def evolve_args(run: Run, params_file: Path, workers: int, cluster: str | None = None) -> list[str]:
    """The ``gp evolve`` command line of ``run``: resumed if its directory was started; on
    the scheduler at ``cluster``, if given."""
    gp = program_path("gp")
    on = ["--cluster", cluster] if cluster else []
    if run.path.exists():
        return [gp, "evolve", "--resume", str(run.path), "--workers", str(workers), "--quiet", *on]
    args = [gp, "evolve", "--params", str(params_file), "--seed", str(run.seed)]
    return args + ["--workers", str(workers), "--out", str(run.path), "--quiet", *on]


def refuse_held(runs: list[Run]) -> None:
    """GPError if a process (an earlier multirun's orphan, say) still writes one of them."""
    for run in runs:
        holder = run.holder()
        if holder is not None:
            raise GPError(
                f"{run.path} is still being written by process {holder} (left from an "
                "earlier multirun?): wait for it to end, or stop it"
            )


def run_all(
    runs: list[Run],
    params_file: Path,
    workers: int,
    progress: TextIO | None = None,
    evaluations: int = 0,
    cluster: str | None = None,
) -> list[Failure]:
    """Run every unfinished run through ``gp evolve`` (on the scheduler at ``cluster``, if
    given); the failures' messages. Progress counts the ``evaluations`` of every run. An
    interruption stops every run it started."""
    todo = [run for run in runs if not run.finished]
    at_once, per_run = share_workers(workers, len(todo), cluster is not None)
    logs = params_file.parent / "logs"
    logs.mkdir(exist_ok=True)
    shown = None
    if progress is not None:
        total, already = len(runs) * evaluations, _evaluations_done(runs)
        shown = Progress(total, "evaluations", progress, already, prefix="multirun: ")
    children = Children()
    with ThreadPoolExecutor(max_workers=at_once) as executor:
        commands = [(r, evolve_args(r, params_file, per_run, cluster)) for r in todo]
        futures = [executor.submit(_evolve, children, r, args, logs) for r, args in commands]
        pending, failures = set(futures), list[Failure]()
        try:
            while pending:
                done, pending = wait(pending, timeout=POLL_SECONDS, return_when=FIRST_COMPLETED)
                failures += [r for f in done if (r := f.result()) is not None]
                if shown:
                    shown.update(_evaluations_done(runs), _detail(runs))
        except BaseException:
            children.stop()
            raise
        finally:
            if shown:
                shown.close()
    return failures


@dataclass(frozen=True)
class Failure:
    """A run that did not end well: ``stopped`` if it can go on (no summary yet)."""

    run: Run
    exit_code: int
    error: str  # its log's last ``Error:`` line of this attempt, if any
    log: Path

    @property
    def stopped(self) -> bool:
        return not self.run.finished

    def __str__(self) -> str:
        verb = "stopped" if self.stopped else "failed"
        why = f": {self.error}" if self.error else f" with exit {self.exit_code}"
        return f"run {self.run.index} (seed {self.run.seed}) {verb}{why} (see {self.log})"


def _evolve(children: Children, run: Run, args: list[str], logs: Path) -> Failure | None:
    log = logs / f"{run.path.name}.log"
    start = _begin_log(log, args)
    exit_code = children.run(args, log)
    if exit_code == 0 and run.finished:
        return None
    return Failure(run, exit_code, _last_error(log, start), log)


def _begin_log(log: Path, args: list[str]) -> int:
    """Append this attempt's header to ``log`` (a resume keeps the earlier ones); where
    this attempt's output begins."""
    with open(log, "a") as out:
        out.write(f"--- {time.strftime('%Y-%m-%d %H:%M:%S')}: {' '.join(args[1:])}\n")
        out.flush()
        return out.tell()


def _last_error(log: Path, start: int) -> str:
    try:
        with open(log, errors="replace") as handle:
            handle.seek(start)
            lines = [line.strip() for line in handle if line.startswith("Error: ")]
    except OSError:
        return ""
    return lines[-1].removeprefix("Error: ") if lines else ""


def failure_message(failures: list[Failure], runs: int, finished: int, multidir: Path) -> str:
    """What a multirun says of its runs that did not end well, and how to go on: one line
    for a lost scheduler (every stopped run's log says the same), else each run's error."""
    stopped = [f for f in failures if f.stopped]
    lost = {m.group(0) if (m := LOST_SCHEDULER.search(f.error)) else "" for f in stopped}
    kept = f"; the {finished} finished are aggregated" if finished else ""
    go_on = f"; go on with: {command_name('gp')} multirun --resume {multidir}" if stopped else ""
    if len(lost) == 1 and "" not in lost:
        others = "".join(f"; {f}" for f in failures if not f.stopped)
        where = f"see {failures[0].log.parent}"
        return (
            f"the runs stopped: {lost.pop()}; {len(stopped)} of {runs} runs unfinished "
            f"({where}){others}{kept}{go_on}"
        )
    head = "no run finished" if not finished else f"{len(failures)} of {runs} runs did not end well"
    return f"{head}: {'; '.join(str(f) for f in failures)}{kept}{go_on}"


def _detail(runs: list[Run]) -> str:
    finished = sum(run.finished for run in runs)
    bests = [b for b in (_last_best(run.path / "evolution.csv") for run in runs) if b is not None]
    best = f"  best {min(bests):.6g}" if bests else ""
    return f"{finished}/{len(runs)} runs finished{best}"


def _last_best(path: Path) -> float | None:
    try:
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
        return float(rows[-1]["best_so_far"]) if rows else None
    except (OSError, KeyError, ValueError):
        return None


def _evaluations_done(runs: list[Run]) -> int:
    """Rows written to the runs' evolution.csv files so far."""
    return sum(_rows(run.path / "evolution.csv") for run in runs)


def _rows(path: Path) -> int:
    if not path.is_file():
        return 0
    with open(path) as handle:
        return max(0, sum(1 for _ in handle) - 1)


def multirun(
    multidir: Path,
    params_toml: str,
    base_seed: int,
    runs: int,
    workers: int,
    progress: TextIO | None = None,
    cluster: str | None = None,
) -> dict:
    """Set up (or go on with) ``multidir``, run every run (on the scheduler at ``cluster``,
    if given), and aggregate the finished ones. The caller holds ``multidir``'s lock
    (:func:`gp.run.outdir.claim`)."""
    params_file = multidir / "params.toml"
    all_runs = plan_runs(multidir, base_seed, runs)
    refuse_held(all_runs)
    write_atomically(params_file, params_toml)
    plan = {"runs": runs, "base_seed": base_seed, "seeds": "run r has seed base_seed + r"}
    write_atomically(multidir / MULTIRUN_PLAN, json.dumps(plan, indent=2) + "\n")
    evaluations = tomllib.loads(params_toml).get("evaluations", Params().evaluations)
    failures = run_all(all_runs, params_file, workers, progress, evaluations, cluster)
    finished = [run for run in all_runs if run.finished]
    result = aggregate(multidir, finished) if finished else {}
    if failures:
        raise GPError(failure_message(failures, runs, len(finished), multidir))
    return result
