"""NSGA-II's ranking of a population by its objectives (Deb, Pratap, Agarwal and Meyarivan
2002), for ``selection = "nsga2"`` (docs/model.md §9).

The non-dominated sort and the crowding distance are DEAP's own
(``deap.tools.emo.sortNondominated`` and ``assignCrowdingDist``), not a copy: front 0 is
the members no other member dominates, front k + 1 those dominated only by members of
fronts 0 … k; a member's crowding distance is, summed over the objectives, the gap
between its neighbours on that objective within its front over the front's range (∞ at
the ends; objectives constant over the front are left out, see :func:`_crowding`). The
crowded comparison prefers the lower front, then the larger distance.

The engine's steady-state NSGA-II (ssNSGA-II: Durillo, Nebro, Luna and Alba 2009, as
jMetal's ``SteadyStateNSGAII``): each parent is the winner of a tournament on the crowded
comparison; the child joins its population and the worst of the N + 1 — of the last
front, the least crowding distance, a tie drawn uniformly — leaves (the child itself, if
it is that one). Every draw is from the run's ``random.Random``; DEAP draws nothing here.
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass

from deap import base
from deap.tools import emo

from gp.engine.objectives import WEIGHTS

_FITNESS: dict[tuple[float, ...], type[base.Fitness]] = {}


def _fitness_class(weights: tuple[float, ...]) -> type[base.Fitness]:
    """DEAP's Fitness of these weights (a class attribute: one class per set of weights)."""
    if weights not in _FITNESS:
        _FITNESS[weights] = type("_Fitness", (base.Fitness,), {"weights": weights})
    return _FITNESS[weights]


class _Entry:
    """What DEAP sorts: an object with a ``fitness``; ``index`` is its member's place."""

    __slots__ = ("fitness", "index")

    def __init__(
        self, index: int, objectives: Sequence[float], weights: tuple[float, ...] = WEIGHTS
    ) -> None:
        self.index = index
        self.fitness = _fitness_class(weights)(tuple(objectives))


class _Point:
    """What DEAP's crowding distance reads (``values``) and writes (``crowding_dist``)."""

    __slots__ = ("values", "crowding_dist")

    def __init__(self, values: tuple[float, ...]) -> None:
        self.values = values
        self.crowding_dist = 0.0


class _Crowded:
    __slots__ = ("fitness",)

    def __init__(self, values: tuple[float, ...]) -> None:
        self.fitness = _Point(values)


@dataclass(frozen=True)
class Ranking:
    """Each member's front (0: non-dominated) and crowding distance, by member index."""

    front: tuple[int, ...]
    crowding: tuple[float, ...]

    def better(self, a: int, b: int) -> bool:
        """Member ``a`` wins the crowded comparison against ``b`` (strictly)."""
        if self.front[a] != self.front[b]:
            return self.front[a] < self.front[b]
        return self.crowding[a] > self.crowding[b]

    def tied(self, a: int, b: int) -> bool:
        return self.front[a] == self.front[b] and self.crowding[a] == self.crowding[b]

    def order(self) -> list[int]:
        """Member indices best first by the crowded comparison (ties: lower index first)."""
        return sorted(range(len(self.front)), key=lambda i: (self.front[i], -self.crowding[i]))


def rank(objectives: Sequence[Sequence[float]], weights: tuple[float, ...] = WEIGHTS) -> Ranking:
    """The fronts and crowding distances of members with these objectives (of ``weights``,
    DEAP's: +1 maximised, -1 minimised; by default those of
    :data:`gp.engine.objectives.NAMES`). Each front's distances are computed with its
    members in index order, so equal objectives always get the same distances."""
    entries = [_Entry(i, values, weights) for i, values in enumerate(objectives)]
    fronts = emo.sortNondominated(entries, len(entries))
    front = [0] * len(entries)
    crowding = [0.0] * len(entries)
    for number, members in enumerate(fronts):
        indices = sorted(entry.index for entry in members)
        distances = _crowding([objectives[i] for i in indices])
        for index, distance in zip(indices, distances, strict=True):
            front[index], crowding[index] = number, distance
    return Ranking(tuple(front), tuple(crowding))


def _crowding(points: list[Sequence[float]]) -> list[float]:
    """DEAP's crowding distances of one front's points, over the objectives that vary
    within it: for an objective constant over the front DEAP would give the first and
    last point, by their place in the list alone, an infinite distance. A front of one
    point, or of equal points, is all infinite (none is more crowded than another)."""
    varying = [k for k in range(len(points[0])) if len({p[k] for p in points}) > 1]
    if not varying:
        return [math.inf] * len(points)
    crowded = [_Crowded(tuple(float(p[k]) for k in varying)) for p in points]
    emo.assignCrowdingDist(crowded)
    return [c.fitness.crowding_dist for c in crowded]


def non_dominated(
    objectives: Sequence[Sequence[float]], weights: tuple[float, ...] = WEIGHTS
) -> list[int]:
    """Indices of the members no other member dominates (front 0), in index order."""
    entries = [_Entry(i, values, weights) for i, values in enumerate(objectives)]
    if not entries:
        return []
    (first,) = emo.sortNondominated(entries, len(entries), first_front_only=True)
    return sorted(entry.index for entry in first)


def tournament(
    ranking: Ranking, size: int, rng: random.Random, sizes: Sequence[int] | None = None
) -> int:
    """Index of the winner of ``size`` members drawn with replacement, by the crowded
    comparison; of tied ones the smaller tree when ``sizes`` are given (lexicographic
    parsimony), else the first drawn. Draws as :func:`gp.engine.operators.tournament` does."""
    count = len(ranking.front)
    best = rng.randrange(count)
    for _ in range(size - 1):
        contender = rng.randrange(count)
        if ranking.better(contender, best) or (
            sizes is not None and ranking.tied(contender, best) and sizes[contender] < sizes[best]
        ):
            best = contender
    return best


def worst(ranking: Ranking, rng: random.Random) -> int:
    """The member that leaves: of the last front, the least crowding distance; a tie is
    drawn uniformly (no draw without a tie)."""
    last = max(ranking.front)
    candidates = [i for i, number in enumerate(ranking.front) if number == last]
    least = min(ranking.crowding[i] for i in candidates)
    ties = [i for i in candidates if ranking.crowding[i] == least]
    return ties[0] if len(ties) == 1 else ties[rng.randrange(len(ties))]
