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
from pathlib import Path
from typing import Any

import numpy as np

from gp.evaluate import SEED_RANGE, evaluation_args, evaluation_seed
from gp.params import Params
from gp.programs import ProcessPool

VALIDATION_STREAM = 2**32  # beyond every evaluation number


def validation_seed(run_seed: int, evaluations: int, trials: int, count: int) -> int:
    """The first seed S of ``count`` trials S .. S + count − 1 that meet no evaluation's
    trials (evaluations 0 .. ``evaluations`` − 1, ``trials`` each)."""
    used = sorted(evaluation_seed(run_seed, e) for e in range(evaluations))
    for attempt in range(1000):
        state = np.random.SeedSequence([run_seed, VALIDATION_STREAM, attempt]).generate_state(1)
        start = int(state[0]) % (SEED_RANGE - count)
        if not any(s < start + count and start < s + trials for s in used):
            return start
    raise AssertionError("no fresh seeds in 1000 attempts")  # needs about 10**8 evaluations


def validate(best_py: Path, params: Params, evaluations: int) -> dict[str, Any]:
    """``summary.json``'s validation fields: the fresh trials' mean and spread, or why they
    could not be flown (the run's own result stands either way)."""
    count = params.validation_trials
    seed = validation_seed(params.seed, evaluations, params.trials, count)
    fields: dict[str, Any] = {"validation_trials": count, "validation_seed": seed}
    args = [*evaluation_args(best_py, params.replace(trials=count), seed, out=None), "--json"]
    timeout = params.timeout * max(1.0, count / params.trials)
    answer = ProcessPool("simulate", 1, timeout).run(args)
    try:
        if not answer.ok:
            raise ValueError(answer.stderr.strip() or f"exit {answer.exit}")
        values = [float(t["fitness"]) for t in json.loads(answer.stdout)["trials"]]
        if len(values) != count or not all(math.isfinite(v) for v in values):
            raise ValueError(f"expected {count} finite fitnesses")
    except (ValueError, KeyError, TypeError) as exc:
        return fields | {"validated_fitness": None, "validation_failure": str(exc)}
    return fields | {
        "validated_fitness": statistics.fmean(values),
        "validated_std": statistics.stdev(values) if count > 1 else None,
        "validated_min": min(values),
        "validated_max": max(values),
    }
