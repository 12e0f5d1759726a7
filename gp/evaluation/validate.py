"""The best of run re-flown on fresh trials: its validated fitness.

A best picked on a few noisy trials is optimistic (it won partly by luck of its starts), so
at the end of a run ``gp evolve`` flies ``best.py`` once more on ``validation_trials``
trials (100 by default) whose seeds no evaluation of the run used, and records their mean,
spread and seed in ``summary.json``. The seeds come from ``SeedSequence([run_seed, 2**32,
attempt])``, a stream no evaluation seed (``SeedSequence([run_seed, e])``) draws from,
and are checked against every evaluation's seeds S .. S + trials − 1.
"""

from __future__ import annotations

import json
import math
import statistics
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any, cast

import numpy as np

from gp.engine.jobs import SEED_RANGE, evaluation_seed
from gp.errors import GPError
from gp.evaluation.individual import evaluation_args
from gp.evaluation.programs import Answer, ProcessPool
from gp.params import Params

VALIDATION_STREAM = 2**32  # beyond every evaluation number
Simulate = Callable[[list[str], float], Answer]  # a command line and its timeout: a pool's run


def validation_seed(run_seed: int, evaluations: int, trials: int, count: int) -> int:
    """The first seed S of ``count`` trials S .. S + count − 1 that meet no evaluation's
    trials (evaluations 0 .. ``evaluations`` − 1, ``trials`` each)."""
    return fresh_seed(run_seed, evaluations, trials, count, VALIDATION_STREAM)


def fresh_seed(
    run_seed: int,
    evaluations: int,
    trials: int,
    count: int,
    stream: int,
    avoid: tuple[tuple[int, int], ...] = (),
) -> int:
    """The first seed S drawn from ``SeedSequence([run_seed, stream, attempt])`` whose
    ``count`` trials meet no evaluation's trials nor any ``(first, count)`` of ``avoid``."""
    used = sorted(evaluation_seed(run_seed, e) for e in range(evaluations))
    taken = [(s, trials) for s in used] + list(avoid)
    for attempt in range(1000):
        state = np.random.SeedSequence([run_seed, stream, attempt]).generate_state(1)
        start = int(state[0]) % (SEED_RANGE - count)
        if not any(s < start + count and start < s + n for s, n in taken):
            return start
    raise AssertionError("no fresh seeds in 1000 attempts")  # needs about 10**8 evaluations


def validate(
    best_py: Path, params: Params, evaluations: int, simulate: Simulate | None = None
) -> dict[str, Any]:
    """``summary.json``'s validation fields: the fresh trials' mean and spread, or why they
    could not be flown (the run's own result stands either way). ``simulate`` (the run's
    own servers, or its cluster) flies them in ``params.worker_count`` chunks at once,
    trials S .. S + a − 1, S + a .. and so on, which fly as they would in one call (trial
    k depends on S + k alone); without it, one ``simulate`` process flies them all."""
    count = params.validation_trials
    seed = validation_seed(params.seed, evaluations, params.trials, count)
    fields: dict[str, Any] = {"validation_trials": count, "validation_seed": seed}
    try:
        values = fly_trials(best_py, params, seed, count, simulate)
    except ValueError as exc:
        return fields | {"validated_fitness": None, "validation_failure": str(exc)}
    return fields | {"validated_" + name: value for name, value in spread(values).items()}


def spread(values: list[float]) -> dict[str, float | None]:
    """Mean, sample standard deviation (None for one value), minimum and maximum."""
    return {
        "fitness": statistics.fmean(values),
        "std": statistics.stdev(values) if len(values) > 1 else None,
        "min": min(values),
        "max": max(values),
    }


def fly_trials(
    module: Path, params: Params, seed: int, count: int, simulate: Simulate | None = None
) -> list[float]:
    """The fitnesses of ``module`` on trials seed .. seed + count − 1 under the run's
    settings, in chunks as :func:`validate` says; a ValueError saying what failed."""
    chunks = _chunks(seed, count, params.worker_count if simulate else 1)
    call = simulate or ProcessPool("simulate", 1, params.timeout).run
    flown = _fly_all(module, params, call, chunks)
    return [value for chunk in flown for value in chunk]


def _chunks(seed: int, count: int, parts: int) -> list[tuple[int, int]]:
    """(first seed, trials) of ``parts`` runs of seeds covering seed .. seed + count − 1."""
    parts = max(1, min(parts, count))
    sizes = [count // parts + (i < count % parts) for i in range(parts)]
    starts = [seed + sum(sizes[:i]) for i in range(parts)]
    return list(zip(starts, sizes, strict=True))


def _fly_all(
    best_py: Path, params: Params, call: Simulate, chunks: list[tuple[int, int]]
) -> list[list[float]]:
    """Each chunk's fitnesses, flown at once from daemon threads: Ctrl-C stops the waiting
    here at once (a thread pool would wait for its chunks to finish), and the servers the
    run then kills end the threads' calls."""
    flown: list[list[float] | BaseException] = [ValueError("not flown")] * len(chunks)

    def fly(i: int) -> None:
        try:
            flown[i] = _fly(best_py, params, call, *chunks[i])
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread
            flown[i] = exc

    threads = [threading.Thread(target=fly, args=(i,), daemon=True) for i in range(len(chunks))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for result in flown:
        if isinstance(result, BaseException):
            raise result
    return cast(list[list[float]], flown)  # every chunk flown: none is an exception


def _fly(best_py: Path, params: Params, call: Simulate, seed: int, count: int) -> list[float]:
    """The fitnesses of trials seed .. seed + count − 1; a ValueError saying what failed."""
    args = [*evaluation_args(best_py, params.replace(trials=count), seed, out=None), "--json"]
    where = f"trials {seed} .. {seed + count - 1}"
    try:
        answer = call(args, params.timeout * max(1.0, count / params.trials))
    except GPError as exc:  # a cluster that went away: the run's own result stands
        raise ValueError(f"{where}: {exc}") from None
    try:
        if not answer.ok:
            raise ValueError(answer.stderr.strip() or f"exit {answer.exit}")
        values = [float(t["fitness"]) for t in json.loads(answer.stdout)["trials"]]
        if len(values) != count or not all(math.isfinite(v) for v in values):
            raise ValueError(f"expected {count} finite fitnesses")
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"{where}: {exc}") from None
    return values
