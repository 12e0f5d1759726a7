"""A whole ``gp evolve`` run: set up or reopen the run directory, loop, checkpoint, finish."""

from __future__ import annotations

import random
import sys
import time
from pathlib import Path

import click

from gp import checkpoint
from gp.errors import GPError
from gp.evaluate import Evaluator, FileEvaluator, Result
from gp.params import Params
from gp.rundir import RunDir
from gp.steady_state import Row, State, run, start
from primitives.progress import Progress

CHECKPOINT_SECONDS = 1.0  # a kill loses at most about this much work (and never correctness)
SPEED_ONLY = ("workers", "timeout", "pipeline")  # what --resume may change


def new_run(path: Path, params: Params, force: bool = False) -> tuple[RunDir, State]:
    """A fresh run directory with its initial population and first checkpoint."""
    run_dir = RunDir.create(path, params, force)
    rng = random.Random(params.seed)
    state = start(params, rng)
    state.rng_state = rng.getstate()
    checkpoint.save(run_dir.checkpoint, state)
    return run_dir, state


def reopen_run(path: Path, changes: dict) -> tuple[RunDir, Params, State]:
    """A run directory to go on with; only speed-only parameters may change."""
    run_dir = RunDir.open(path)
    refused = sorted(set(changes) - set(SPEED_ONLY))
    if refused:
        raise GPError(
            f"--resume goes on with {path}/params.toml; it cannot change {', '.join(refused)} "
            f"(only {', '.join(SPEED_ONLY)})"
        )
    params = run_dir.params().replace(**changes)
    state = checkpoint.load(run_dir.checkpoint)
    run_dir.truncate_csv(state.inserted)  # rows written after the last checkpoint are redone
    run_dir.truncate_failures(state.inserted)  # and so are their failures
    return run_dir, params, state


def execute(
    run_dir: RunDir,
    params: Params,
    state: State,
    evaluator: Evaluator | None = None,
    show_progress: bool = True,
) -> dict:
    """Run ``state`` to the end; the summary of the finished run."""
    rng = random.Random()
    rng.setstate(state.rng_state)
    evaluator = evaluator or FileEvaluator(run_dir.individuals, params)
    bookkeeper = _Bookkeeper(run_dir, params, state, show_progress)
    try:
        run(params, evaluator, rng, state, bookkeeper.on_insert)
    finally:
        evaluator.close()
        bookkeeper.close()
    state.elapsed = bookkeeper.elapsed()
    checkpoint.save(run_dir.checkpoint, state)
    return run_dir.finish(state, params)


class _Bookkeeper:
    """What happens at each insertion: CSV row, failure log, progress, checkpoint."""

    def __init__(self, run_dir: RunDir, params: Params, state: State, show: bool) -> None:
        self.run_dir = run_dir
        self.earlier = state.elapsed
        self.started = self.last_save = time.monotonic()
        total, done = params.evaluations, state.inserted
        self.progress = Progress(total, "evaluations", sys.stderr, done) if show else None
        self.warned = False  # the first failure is shown on stderr, all go to failures.log

    def elapsed(self) -> float:
        return self.earlier + time.monotonic() - self.started

    def on_insert(self, row: Row, result: Result, state: State) -> None:
        self.run_dir.append(row)
        if not result.ok:
            self.run_dir.log_failure(row, result.failure)
            self._warn_once(row, result.failure)
        if self.progress:
            detail = f"best {row.best_so_far:.6g}  mean {row.population_mean:.6g}"
            self.progress.update(state.inserted, detail)
        if time.monotonic() - self.last_save >= CHECKPOINT_SECONDS:
            state.elapsed = self.elapsed()
            checkpoint.save(self.run_dir.checkpoint, state)
            self.last_save = time.monotonic()

    def _warn_once(self, row: Row, failure: str) -> None:
        if not self.warned:
            lines = [line.strip() for line in failure.splitlines() if line.strip()] or ["failed"]
            gist = lines[0] if len(lines) == 1 else f"{lines[0]} {lines[-1]}"
            where = self.run_dir.failures
            click.echo(f"evaluation {row.evaluation}: {gist} (all failures: {where})", err=True)
            self.warned = True

    def close(self) -> None:
        if self.progress:
            self.progress.close()
