"""The island model (docs/model.md §9): ``islands`` populations of ``population`` members
evolving side by side, with migration around a ring.

- **Layout.** The run's one population list holds island k's members at
  ``k·P … (k + 1)·P − 1`` (P = ``population``); one island is today's single population.
- **Initial populations.** Evaluations 0 … I·P − 1 (I = ``islands``); evaluation e is a
  member of island e // P.
- **Children.** Evaluation e ≥ I·P is bred on island (e − I·P) mod I, from its members
  only, and joins it: the islands take turns in a fixed order, so which island a child
  belongs to never depends on the workers. Every island's evaluations go through the one
  evaluator (the worker pool, or a cluster).
- **Migration.** Right after the insertion that makes the evaluations since the initial
  populations a multiple of ``migration_interval``, each island's best ``migrants``
  (lowest fitness, or first by the crowded comparison under NSGA-II), chosen on every
  island before any arrives, replace as many distinct members of the next island
  (k + 1 mod I), drawn uniformly: copies, carrying their fitness and objectives.
"""

from __future__ import annotations

import random
from typing import TYPE_CHECKING

from gp.engine.selection import best_first
from gp.params import Params

if TYPE_CHECKING:
    from gp.engine.population import Member


def island_of(evaluation: int, params: Params) -> int:
    """The island evaluation number ``evaluation`` belongs to."""
    total = params.total_population
    if evaluation < total:
        return evaluation // params.population
    return (evaluation - total) % params.islands


def offset(island: int, params: Params) -> int:
    """The index of the island's first member in the run's population list."""
    return island * params.population


def members(population: list[Member], island: int, params: Params) -> list[Member]:
    start = offset(island, params)
    return population[start : start + params.population]


def migration_due(inserted: int, params: Params) -> bool:
    """Whether migration follows the insertion that made ``inserted`` evaluations."""
    bred = inserted - params.total_population
    return params.islands > 1 and bred > 0 and bred % params.migration_interval == 0


def migrate(population: list[Member], params: Params, rng: random.Random) -> None:
    """Each island's best ``migrants`` replace random members of the next island."""
    if params.migrants == 0:
        return
    emigrants = [
        [island_members[i] for i in best_first(island_members, params)[: params.migrants]]
        for island_members in (members(population, k, params) for k in range(params.islands))
    ]
    for island, group in enumerate(emigrants):
        destination = offset((island + 1) % params.islands, params)
        places = rng.sample(range(params.population), len(group))
        for member, place in zip(group, places, strict=True):
            population[destination + place] = member
