"""An evaluation's objectives: what each of its trials reports, averaged over its trials.

The fitness (docs/model.md §7) folds four things a trial measures into one number; kept
apart they are the objectives of multi-objective selection (``selection = "nsga2"``,
:mod:`gp.engine.nsga2`) and are recorded for every evaluation in evolution.csv and the
checkpoint, whatever the selection:

- ``crashes``: vehicles crashed (minimised);
- ``center_dist``: C, the summed distance to the swarm's centre (minimised);
- ``target_dist``: D, the summed distance to each vehicle's target (minimised);
- ``targets_reached``: R, the (vehicle, target) pairs reached (maximised).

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

NAMES = ("crashes", "center_dist", "target_dist", "targets_reached")
# +1 maximised, -1 minimised: DEAP's weights, in the order of NAMES
WEIGHTS = (-1.0, -1.0, -1.0, 1.0)

Objectives = tuple[float, ...]


def from_report(report: dict[str, Any]) -> Objectives:
    """The mean of each objective over a simulate report's trials; () for a report of a
    fitness alone (no ``trials``), ValueError for trials that are empty, or a value that is
    missing or not a finite number."""
    if "trials" not in report:
        return ()
    trials = report["trials"]
    if not isinstance(trials, list) or not trials:
        raise ValueError(f"expected a non-empty list of trials, got {trials!r}")
    means = []
    for name in NAMES:
        values = [float(trial[name]) for trial in trials]
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"trial {name}: expected finite numbers, got {values}")
        means.append(math.fsum(values) / len(values))
    return tuple(means)


def worst(vehicles: int, worst_fitness: float) -> Objectives:
    """The objectives of a failed evaluation, as its fitness is the worst: every vehicle
    crashed, C and D at the worst fitness, no target reached (dominated by any flight)."""
    return (float(vehicles), worst_fitness, worst_fitness, 0.0)


def check(objectives: Sequence[float], where: str) -> Objectives:
    """``objectives`` as a tuple, or ValueError saying what was expected and what came."""
    values = tuple(float(v) for v in objectives)
    if len(values) != len(NAMES) or not all(math.isfinite(v) for v in values):
        raise ValueError(
            f"{where}: expected {len(NAMES)} finite objectives ({', '.join(NAMES)}), got "
            f"{list(objectives)!r}"
        )
    return values
