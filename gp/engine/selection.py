"""Parents, the member a child replaces and an island's best, by the run's ``selection``.

- ``"fitness"`` (the thesis's): tournament on the fitness (:func:`gp.engine.operators.tournament`),
  the child replaces a member drawn uniformly (``replacement = "uniform"``) or the worst of
  ``replacement_size`` drawn (``"tournament-worst"``); best is lowest fitness.
- ``"nsga2"``: tournament on NSGA-II's crowded comparison, the child joins and the worst of
  the N + 1 leaves (:mod:`gp.engine.nsga2`); best is first by the crowded comparison.

Each function works on one population (an island's members, :mod:`gp.engine.islands`).
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from gp.engine import nsga2
from gp.engine.jobs import Job, Result
from gp.engine.objectives import weights_of, worst
from gp.engine.operators import replacement, worst_of
from gp.engine.tree import trees_size
from gp.errors import GPError
from gp.params import Params

if TYPE_CHECKING:
    from gp.engine.population import Member


def chooser(
    members: Sequence[Member], params: Params, rng: random.Random
) -> Callable[[], int] | None:
    """How a parent is drawn from ``members`` as they stand: None for the fitness
    tournament (:func:`gp.engine.operators.breed`'s own), else an NSGA-II tournament."""
    if params.selection == "fitness":
        return None
    ranking = nsga2.rank([m.objectives for m in members], _weights(params))
    sizes = [trees_size(m.trees) for m in members] if params.parsimony else None
    return lambda: nsga2.tournament(ranking, params.tournament_size, rng, sizes)


def replaced(
    members: Sequence[Member], child: Member, params: Params, rng: random.Random
) -> int | None:
    """The index of the member ``child`` replaces; None when the child itself is the one
    that leaves (NSGA-II: it is the worst of the N + 1)."""
    if params.selection == "fitness" and params.replacement == "tournament-worst":
        return worst_of([m.fitness for m in members], params.replacement_size, rng)
    if params.selection == "fitness":
        return replacement(len(members), rng)
    ranking = nsga2.rank([m.objectives for m in members] + [child.objectives], _weights(params))
    leaving = nsga2.worst(ranking, rng)
    return None if leaving == len(members) else leaving


def best_first(members: Sequence[Member], params: Params) -> list[int]:
    """Indices of ``members``, the best first (ties: the lower index first)."""
    if params.selection == "nsga2":
        return nsga2.rank([m.objectives for m in members], _weights(params)).order()
    return sorted(range(len(members)), key=lambda i: (members[i].fitness, i))


def member_objectives(params: Params, job: Job, result: Result) -> tuple[float, ...]:
    """The objectives a new member carries: the evaluation's, the worst for a failure, ()
    when an in-process evaluator gives none (refused when selection needs them)."""
    if not result.ok:
        return worst(params.vehicles, params.worst_fitness, params.objective_names)
    if not result.objectives and params.selection == "nsga2":
        raise GPError(
            f"selection nsga2: expected the objectives of evaluation {job.evaluation}, got "
            "none (the evaluator reports only a fitness)"
        )
    return tuple(result.objectives)


def _weights(params: Params) -> tuple[float, ...]:
    return weights_of(params.objective_names)
