"""An evaluation's objectives: what each of its trials reports, averaged over its trials.

The fitness (docs/model.md §7) folds four things a trial measures into one number; kept
apart they are the objectives of multi-objective selection (``selection = "nsga2"``,
:mod:`gp.engine.nsga2`) and are recorded for every evaluation in evolution.csv and the
checkpoint, whatever the selection:

- ``crashes``: vehicles crashed (minimised);
- ``center_dist``: C, the summed distance to the swarm's centre (minimised);
- ``target_dist``: D, the summed distance to each vehicle's target (minimised);
- ``targets_reached``: R, the (vehicle, target) pairs reached (maximised).

A run may choose others (``objectives``, :data:`CATALOGUE`): the missions' ``fuel`` and
``completion_time`` (docs/model.md §7), and a recon mission's ``unseen`` (U) and ``coverage``.

>>> report = {"trials": [
...     {"crashes": 2, "center_dist": 10.0, "target_dist": 40.0, "targets_reached": 6},
...     {"crashes": 0, "center_dist": 20.0, "target_dist": 60.0, "targets_reached": 8}]}
>>> from_report(report)
(1.0, 15.0, 50.0, 7.0)
>>> from_report({"fitness": 3.0})
()
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from gp.params_check import DEFAULT_OBJECTIVES, OBJECTIVE_WEIGHTS

# every objective a simulate trial reports (+1 maximised, -1 minimised: DEAP's weights),
# and a run's by default; the parameters' range, so declared with their checks
CATALOGUE = OBJECTIVE_WEIGHTS
NAMES = DEFAULT_OBJECTIVES


def weights_of(names: Sequence[str]) -> tuple[float, ...]:
    return tuple(CATALOGUE[name] for name in names)


WEIGHTS = weights_of(NAMES)

Objectives = tuple[float, ...]


def from_report(report: dict[str, Any], names: Sequence[str] = NAMES) -> Objectives:
    """The mean of each objective ``names`` over a simulate report's trials; () for a report
    of a fitness alone (no ``trials``), ValueError for trials that are empty, or a value
    that is missing or not a finite number."""
    if "trials" not in report:
        return ()
    trials = report["trials"]
    if not isinstance(trials, list) or not trials:
        raise ValueError(f"expected a non-empty list of trials, got {trials!r}")
    means = []
    for name in names:
        values = [float(trial[name]) for trial in trials]
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"trial {name}: expected finite numbers, got {values}")
        means.append(math.fsum(values) / len(values))
    return tuple(means)


def worst(vehicles: int, worst_fitness: float, names: Sequence[str] = NAMES) -> Objectives:
    """The objectives of a failed evaluation, as its fitness is the worst: every vehicle
    crashed, what is minimised at the worst fitness, what is maximised 0 (dominated by any
    flight)."""
    return tuple(
        float(vehicles) if name == "crashes" else worst_fitness if CATALOGUE[name] < 0 else 0.0
        for name in names
    )


def check(objectives: Sequence[float], where: str, names: Sequence[str] = NAMES) -> Objectives:
    """``objectives`` as a tuple, or ValueError saying what was expected and what came."""
    values = tuple(float(v) for v in objectives)
    if len(values) != len(names) or not all(math.isfinite(v) for v in values):
        raise ValueError(
            f"{where}: expected {len(names)} finite objectives ({', '.join(names)}), got "
            f"{list(objectives)!r}"
        )
    return values
