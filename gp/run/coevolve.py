"""A whole ``gp coevolve`` run: set up or reopen its directory, loop, checkpoint, and end
with the master tournament (:mod:`gp.run.master`) and the champions.

The directory is locked from :func:`new_run` or :func:`reopen_run` until :func:`execute`
ends. Rows are appended as each side inserts; the checkpoint follows at most every
:data:`CHECKPOINT_SECONDS`, and a resume checks the directory against it
(:func:`gp.run.verify.verify_coevolution`: parameters, map file, counters, rows), truncates
each side's rows to its checkpoint and redoes the rest, so a killed and resumed run writes
what an uninterrupted one does. The encounters fly on the local programs or, given a
cluster, on its workers (:func:`gp.cluster.evaluator.encounters_for`), with the same
files.
"""

from __future__ import annotations

import json
import random
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from gp.cluster.client import Cluster
from gp.engine.coevolution import TEAM_OBJECTIVES, CoState, EncounterEvaluator, begin, run
from gp.engine.jobs import Result
from gp.engine.opponents import SIDES
from gp.engine.population import Row
from gp.errors import GPError, naming_the_file
from gp.params import Params
from gp.run import master
from gp.run.checkpoint import SPEED_ONLY, map_sha256
from gp.run.coevolve_dir import CoRunDir
from gp.run.verify import verify_coevolution
from primitives.atomic_write import write_atomically
from primitives.individual import individual_text
from primitives.progress import Progress

CHECKPOINT_SECONDS = 1.0  # a kill loses at most about this much work (never correctness)


def new_run(path: Path, params: Params, force: bool = False) -> tuple[CoRunDir, CoState]:
    """A fresh run directory with both initial populations and a first checkpoint."""
    map_digest = map_sha256(params.map)  # an unreadable map: refused before writing
    run_dir = CoRunDir.create(path, params, force)
    run_dir.map_sha256 = map_digest
    try:
        state = begin(params, random.Random(params.seed))
        run_dir.save(state, params)
    except BaseException:
        run_dir.release()
        raise
    return run_dir, state


def reopen_run(path: Path, changes: dict[str, Any]) -> tuple[CoRunDir, Params, CoState]:
    """A run to go on with, verified against its checkpoint; only speed-only parameters
    may change."""
    refused = sorted(set(changes) - set(SPEED_ONLY))
    if refused:
        raise GPError(
            f"--resume goes on with {path}/params.toml; it cannot change {', '.join(refused)} "
            f"(only {', '.join(SPEED_ONLY)})"
        )
    run_dir = CoRunDir.open(path)
    try:
        stored = run_dir.params()
        point = run_dir.load()
        verify_coevolution(run_dir, stored, point)
        # a checkpoint older than the map's digest has none: guard the map from now on
        run_dir.map_sha256 = point.map_sha256 or map_sha256(stored.map)
        state = point.state
        for side, own in zip(run_dir.sides, state.sides, strict=True):
            side.objectives = TEAM_OBJECTIVES
            side.truncate_csv(own.inserted)  # rows after the checkpoint are redone
            side.truncate_failures(own.inserted)
    except BaseException:
        run_dir.release()
        raise
    return run_dir, stored.replace(**changes), state


def execute(
    run_dir: CoRunDir,
    params: Params,
    state: CoState,
    evaluator: EncounterEvaluator | None = None,
    show_progress: bool = True,
    cluster: Cluster | None = None,
) -> dict[str, Any]:
    """Run ``state`` to the end, fly the master tournament; the finished run's summary.
    ``evaluator`` None: the real programs (on ``cluster``'s workers, if given), with files
    under the run's directory."""
    try:
        from gp.cluster.evaluator import encounters_for  # dask's distributed: 0.5 s

        evaluator = evaluator or encounters_for(run_dir.path, params, cluster)
        try:
            rng = random.Random()
            rng.setstate(state.rng_state)
            bookkeeper = _Bookkeeper(run_dir, params, state, show_progress)
            try:
                run(params, evaluator, rng, state, bookkeeper.on_insert)
            finally:
                bookkeeper.close()
            state.elapsed = bookkeeper.elapsed()
            run_dir.save(state, params)
            tournament = master.fly(params, evaluator, state.champions)
        except BaseException:
            evaluator.close(now=True)
            raise
        evaluator.close()
        return finish(run_dir, params, state, tournament)
    finally:
        run_dir.release()


def finish(
    run_dir: CoRunDir, params: Params, state: CoState, tournament: master.Tournament
) -> dict[str, Any]:
    """Write the champions, the master tournament and summary.json; the summary."""
    from gp.plots.master import plot_ciao, plot_master  # slow to import: only to draw

    chosen = [tournament.champion(side) for side in (0, 1)]
    champions = [state.champions[side][chosen[side]] for side in (0, 1)]
    title = f"{run_dir.path.name}: master tournament, {params.champion_trials} trials a pair"
    with naming_the_file():
        for side, champion in zip(run_dir.sides, champions, strict=True):
            write_atomically(side.path / "champion.sexpr", individual_text(champion.trees))
            side.redraw_fitness(params.population)
        both = (champions[0].trees[0], champions[1].trees[0])
        write_atomically(run_dir.path / "champion.sexpr", individual_text(both))
        write_atomically(run_dir.path / "master.csv", master.table(tournament, state.champions))
        write_atomically(run_dir.path / "master.png", plot_master(tournament.matrices, title))
        curves = master.ciao(tournament)
        write_atomically(run_dir.path / "ciao.csv", master.ciao_table(curves))
        ciao_title = f"{run_dir.path.name}: current champions against ancestral opponents"
        write_atomically(run_dir.path / "ciao.png", plot_ciao(curves, ciao_title))
        run_dir.redraw_fitness(params.population)
        summary = _summary(params, state, tournament, chosen)
        write_atomically(run_dir.summary, json.dumps(summary, indent=2) + "\n")
    return summary


def _summary(
    params: Params, state: CoState, tournament: master.Tournament, chosen: list[int]
) -> dict[str, Any]:
    sides = {}
    for side, name in enumerate(SIDES):
        own, champion = state.sides[side], state.champions[side][chosen[side]]
        mean = np.nan_to_num(tournament.matrices[side], nan=params.worst_fitness).mean(
            axis=1 - side
        )[chosen[side]]
        sides[name] = {
            "evaluations": own.inserted,
            "failures": own.failures,
            "flights_saved": own.flights_saved,
            "best_fitness": own.best.fitness if own.best else None,  # against its opponents
            "generations": len(state.champions[side]),
            "champion_generation": chosen[side],
            "champion_evaluation": champion.evaluation,
            "champion_fitness": champion.fitness,  # in-run, against the opponents it met
            "champion_master_fitness": float(mean),  # mean over the master tournament
        }
    return {
        "evaluations": state.inserted,
        "sides": sides,
        "master_pairs": int(tournament.matrices[0].size),
        "master_failures": tournament.failures,
        "seconds": {"elapsed": state.elapsed},  # wall time: the one field a rerun changes
    }


class _Bookkeeper:
    """What happens at each insertion: the side's row, its failure, progress, checkpoint."""

    def __init__(self, run_dir: CoRunDir, params: Params, state: CoState, show: bool) -> None:
        self.run_dir, self.params = run_dir, params
        self.earlier = state.elapsed
        self.started = self.last_save = time.monotonic()
        total, done = params.evaluations, state.inserted
        self.progress = Progress(total, "evaluations", sys.stderr, done) if show else None

    def elapsed(self) -> float:
        return self.earlier + time.monotonic() - self.started

    def on_insert(self, side: int, row: Row, result: Result, state: CoState) -> None:
        self.run_dir.sides[side].append(row)
        if not result.ok:
            self.run_dir.sides[side].log_failure(row, result.failure)
        if self.progress:
            best = [s.best.fitness if s.best else float("nan") for s in state.sides]
            self.progress.update(state.inserted, f"best {best[0]:.6g} / {best[1]:.6g}")
        now = time.monotonic()
        if now - self.last_save >= CHECKPOINT_SECONDS:
            state.elapsed = self.elapsed()
            self.run_dir.save(state, self.params)
            self.last_save = now

    def close(self) -> None:
        if self.progress:
            self.progress.close()
