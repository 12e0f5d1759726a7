"""A whole ``gp evolve`` run: set up or reopen the run directory, loop, checkpoint, finish.

The run directory is locked (:mod:`gp.run.lock`) from :func:`new_run` or :func:`reopen_run`
until :func:`execute` ends, so no second process writes it meanwhile.
"""

from __future__ import annotations

import random
import sys
import time
from pathlib import Path
from typing import Any

import click

from gp.cluster.client import Cluster
from gp.engine.jobs import Evaluator, Result
from gp.engine.population import Row, State
from gp.engine.steady_state import run, start
from gp.errors import GPError, naming_the_file
from gp.evaluation.champion import Champion, choose
from gp.evaluation.individual import ProgramEvaluator, individual_files
from gp.params import Params
from gp.run import checkpoint
from gp.run.checkpoint import SPEED_ONLY
from gp.run.finish import finish
from gp.run.rundir import RunDir
from gp.run.verify import verify
from primitives.progress import Progress

CHECKPOINT_SECONDS = 1.0  # a kill loses at most about this much work (and never correctness)
PLOT_SECONDS = 10.0  # fitness.png is redrawn at most this often while the run goes,
PLOT_SHARE = 0.02  # and its redraws take at most this share of the time (the engine's
# thread draws it, so the workers wait meanwhile; a long run's picture costs more)
EXTENSIBLE = ("evaluations",)  # what --resume may raise, to extend a run


def new_run(path: Path, params: Params, force: bool = False) -> tuple[RunDir, State]:
    """A fresh run directory with its initial population and first checkpoint."""
    map_digest = checkpoint.map_sha256(params.map)  # an unreadable map: refused before writing
    run_dir = RunDir.create(path, params, force)
    run_dir.map_sha256 = map_digest
    try:
        rng = random.Random(params.seed)
        state = start(params, rng)
        state.rng_state = rng.getstate()
        _save(run_dir, state, params)
    except BaseException:
        run_dir.release()
        raise
    return run_dir, state


def reopen_run(path: Path, changes: dict[str, Any]) -> tuple[RunDir, Params, State]:
    """A run directory to go on with, verified against its checkpoint; only speed-only
    parameters may change, and ``evaluations`` may grow (extending the run)."""
    run_dir = RunDir.open(path)
    try:
        stored = run_dir.params()
        point = checkpoint.load(run_dir.checkpoint)
        verify(run_dir, stored, point)
        # a checkpoint older than the map's digest has none: guard the map from now on
        run_dir.map_sha256 = point.map_sha256 or checkpoint.map_sha256(stored.map)
        params = resumed_params(path, stored, changes)
        if params.evaluations != stored.evaluations:
            _extend(run_dir, point.state, stored, params)
        run_dir.truncate_csv(point.state.inserted)  # rows after the checkpoint are redone
        run_dir.truncate_failures(point.state.inserted)  # and so are their failures
    except BaseException:
        run_dir.release()
        raise
    return run_dir, params, point.state


def resumed_params(path: Path, stored: Params, changes: dict[str, Any]) -> Params:
    """The parameters a resume of the run at ``path`` goes on with: ``stored`` with
    ``changes``; GPError where the resume would refuse them (a dry run asks the same)."""
    refused = sorted(set(changes) - set(SPEED_ONLY) - set(EXTENSIBLE))
    if refused:
        raise GPError(
            f"--resume goes on with {path}/params.toml; it cannot change {', '.join(refused)} "
            f"(only {', '.join(SPEED_ONLY)}, and evaluations to extend the run)"
        )
    params = stored.replace(**changes)
    if params.evaluations < stored.evaluations:
        raise GPError(
            f"--resume {path} --evaluations: expected at least the run's "
            f"{stored.evaluations}, got {params.evaluations}: a run is extended, never cut"
        )
    return params


def _extend(run_dir: RunDir, state: State, stored: Params, params: Params) -> None:
    _save(run_dir, state, params)
    run_dir.write_params(params)
    run_dir.summary.unlink(missing_ok=True)  # no longer finished


def _save(run_dir: RunDir, state: State, params: Params) -> None:
    checkpoint.save(run_dir.checkpoint, state, params, run_dir.map_sha256)


def execute(
    run_dir: RunDir,
    params: Params,
    state: State,
    evaluator: Evaluator | None = None,
    show_progress: bool = True,
    validate: bool | None = None,
    cluster: Cluster | None = None,
) -> dict[str, Any]:
    """Run ``state`` to the end (on ``cluster``, if given); the summary of the finished run.
    The best is validated on fresh trials (:mod:`gp.evaluation.validate`) when ``validate``
    says so; by default when the real programs evaluate (``evaluator`` None) and
    ``validation_trials`` > 0."""
    try:
        rng = random.Random()
        rng.setstate(state.rng_state)
        programs: ProgramEvaluator | None = None
        if evaluator is None:  # the real programs': they fly the validation too
            from gp.cluster.evaluator import evaluator_for  # dask's distributed: 0.5 s

            evaluator = programs = evaluator_for(run_dir.individuals, params, cluster)
        bookkeeper = _Bookkeeper(run_dir, params, state, show_progress)
        try:
            try:
                run(params, evaluator, rng, state, bookkeeper.on_insert)
            finally:
                bookkeeper.close()
            state.elapsed = bookkeeper.elapsed()
            _save(run_dir, state, params)
            validated, champion = _validated(run_dir, params, state, validate, programs)
        except BaseException:
            evaluator.close(now=True)  # Ctrl-C in a long validation: kill, do not wait
            raise
        evaluator.close()
        return finish(run_dir, state, params, validated, champion)
    finally:
        run_dir.release()


def _validated(
    run_dir: RunDir,
    params: Params,
    state: State,
    asked: bool | None,
    programs: ProgramEvaluator | None,
) -> tuple[dict[str, Any] | None, Champion | None]:
    """The best's validation fields and the champion (:mod:`gp.evaluation.champion`), flown
    where the run flew its evaluations (the real programs' servers or its cluster's workers,
    each a share), else (a caller's own evaluator) by a process. By default validated when
    the real programs evaluated."""
    wanted = programs is not None if asked is None else asked
    best = state.best
    module = individual_files(run_dir.individuals, best.evaluation)[1] if best else None
    if wanted and params.validation_trials == 0:  # said, not silently left out
        why = "validation_trials = 0 (the champion is flown with the validation)"
        return None, Champion({"champion_fitness": None, "champion_skipped": why}, None, [])
    if not (wanted and params.validation_trials > 0 and module and module.is_file()):
        return None, None
    from gp.evaluation.validate import validate

    fly = programs.fly if programs else None
    started = time.monotonic()
    validated = validate(module, params, state.inserted, fly)
    chosen = time.monotonic()
    champion = choose(run_dir.individuals, state, params, validated, fly)
    # wall seconds of the end's flights (docs/performance.md): not a result, a speed
    validated["end_seconds"] = {
        "validation": chosen - started,
        "champion": time.monotonic() - chosen,
    }
    return validated, champion


class _Bookkeeper:
    """What happens at each insertion: CSV row, failure log, progress, checkpoint, plot."""

    def __init__(self, run_dir: RunDir, params: Params, state: State, show: bool) -> None:
        self.run_dir, self.params = run_dir, params
        self.earlier = state.elapsed
        self.started = self.last_save = self.last_plot = time.monotonic()
        self.plot_wait = PLOT_SECONDS
        total, done = params.evaluations, state.inserted
        self.progress = Progress(total, "evaluations", sys.stderr, done) if show else None
        self.first_failure = ""  # shown on stderr; all of them go to failures.log

    def elapsed(self) -> float:
        return self.earlier + time.monotonic() - self.started

    def on_insert(self, row: Row, result: Result, state: State) -> None:
        self.run_dir.append(row)
        if not result.ok:
            self.run_dir.log_failure(row, result.failure)
            self._warn_once(row, result.failure)
        if state.inserted == self.params.total_population and state.failures == state.inserted:
            raise GPError(
                f"all {state.inserted} evaluations of the initial population failed, the "
                f"first with: {self.first_failure} (all in {self.run_dir.failures})"
            )
        if self.progress:
            detail = f"best {row.best_so_far:.6g}  mean {row.population_mean:.6g}"
            self.progress.update(state.inserted, detail + _failed(state))
        now = time.monotonic()
        if now - self.last_save >= CHECKPOINT_SECONDS:
            state.elapsed = self.elapsed()
            _save(self.run_dir, state, self.params)
            self.last_save = now
        if now - self.last_plot >= self.plot_wait:
            _redraw(self.run_dir, self.params)
            self.last_plot = time.monotonic()
            self.plot_wait = max(PLOT_SECONDS, (self.last_plot - now) / PLOT_SHARE)

    def _warn_once(self, row: Row, failure: str) -> None:
        if not self.first_failure:
            lines = [line.strip() for line in failure.splitlines() if line.strip()] or ["failed"]
            self.first_failure = lines[0] if len(lines) == 1 else f"{lines[0]} {lines[-1]}"
            where = f"(all: {self.run_dir.failures})"
            click.echo(f"evaluation {row.evaluation}: {self.first_failure} {where}", err=True)

    def close(self) -> None:
        if self.progress:
            self.progress.close()


def _failed(state: State) -> str:
    return f"  failed {state.failures}" if state.failures else ""


def _redraw(run_dir: RunDir, params: Params) -> None:
    with naming_the_file():
        run_dir.redraw_fitness(params.total_population)
