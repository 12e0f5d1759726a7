"""NSGA-II's ranking, tournament and steady-state replacement on hand-made objective sets.

Objectives are (crashes, C, D, targets reached): the first three minimised, the last
maximised (gp.engine.objectives).
"""

import math
import random

import pytest

from gp.engine import nsga2, selection
from gp.engine.nsga2 import Ranking
from gp.engine.population import Member
from gp.params import Params

INF = math.inf
# A trade-off between C and D (crashes and targets equal): mutually non-dominated. By hand,
# over the two objectives that vary: C sorted 0 1 3 4 (range 4, DEAP divides by 2 · 4),
# D sorted 0 0.5 2 3 (by 2 · 3): P1 = 3/8 + 2.5/6 = 0.7917, P2 = 3/8 + 2/6 = 0.7083.
P0, P1, P2, P3 = (0, 0, 3, 0), (0, 1, 2, 0), (0, 3, 0.5, 0), (0, 4, 0, 0)
X = (1, 5, 5, 0)  # dominated by P0 (worse or equal in every objective)


@pytest.mark.parametrize(
    ("objectives", "fronts", "crowding"),
    [
        ([P0, P1, P2, P3], (0, 0, 0, 0), (INF, 19 / 24, 17 / 24, INF)),
        # more targets is better: (0, 1, 1, 6) dominates (0, 1, 1, 5), which dominates
        # (1, 2, 2, 4); (2, 0, 5, 0) is the closest to the centre: dominated by none
        ([(0, 1, 1, 5), (1, 2, 2, 4), (0, 1, 1, 6), (2, 0, 5, 0)], (1, 2, 0, 0), (INF,) * 4),
        ([P0, X, P3], (0, 1, 0), (INF, INF, INF)),
        # equal points share a front, and no one of them is more crowded than another
        ([(1, 1, 1, 1), (1, 1, 1, 1), (0, 0, 0, 9)], (1, 1, 0), (INF, INF, INF)),
        # constant objectives (crashes 0, targets 0) give no one an infinite distance; the
        # order of the list does not matter
        ([(0, 1, 2, 0), (0, 0, 4, 0), (0, 4, 0, 0), (0, 2, 1, 0)], (0, 0, 0, 0),
         (2 / 8 + 3 / 8, INF, INF, 3 / 8 + 2 / 8)),
    ],
)  # fmt: skip
def test_fronts_and_crowding_distances(objectives, fronts, crowding):
    ranking = nsga2.rank(objectives)
    assert ranking.front == fronts
    assert ranking.crowding == pytest.approx(crowding)
    assert nsga2.non_dominated(objectives) == [i for i, f in enumerate(fronts) if f == 0]


@pytest.mark.parametrize(
    ("a", "b", "better"),
    [((1, 0.1), (2, INF), True), ((0, 0.5), (0, 0.7), False), ((0, INF), (0, 0.7), True)],
)
def test_the_crowded_comparison_prefers_the_lower_front_then_the_larger_distance(a, b, better):
    ranking = Ranking(front=(a[0], b[0]), crowding=(a[1], b[1]))
    assert ranking.better(0, 1) is better


class Scripted(random.Random):
    """A random.Random whose randrange gives the scripted values, in order."""

    def __init__(self, values):
        super().__init__(0)
        self.values = list(values)

    def randrange(self, *args):
        return self.values.pop(0)


RANKING = Ranking(front=(0, 0, 1, 2, 0), crowding=(INF, 0.5, INF, INF, 0.5))


@pytest.mark.parametrize(
    ("draws", "sizes", "winner"),
    [
        ([3, 2], None, 2),  # front 1 beats front 2
        ([2, 1, 3], None, 1),  # front 0, whatever its distance
        ([1, 0], None, 0),  # same front: the larger distance
        ([4, 1], None, 4),  # a tie: the first drawn
        ([4, 1], [5, 3, 9, 9, 8], 1),  # a tie, parsimony: the smaller tree
    ],
)
def test_tournament_on_the_crowded_comparison(draws, sizes, winner):
    rng = Scripted(draws)
    assert nsga2.tournament(RANKING, len(draws), rng, sizes) == winner
    assert rng.values == []  # exactly one draw per contender


def members(*objectives):
    return [Member(("unitVector",), 1.0, i, i, tuple(o)) for i, o in enumerate(objectives)]


NSGA2 = Params(selection="nsga2")


@pytest.mark.parametrize(
    ("population", "child", "leaves"),
    [
        ((P0, P1, P3, X), P2, 3),  # the dominated member leaves
        ((P0, P1, P2, P3), X, None),  # the child is the dominated one: it never enters
        ((P0, P1, P3), P2, None),  # one front: the least crowded is the child (0.708)
        ((P0, P2, P3), P1, 1),  # ... and here P2, a member
        ((P2, P0, X, P3), P1, 2),
    ],
)
def test_the_worst_of_the_population_and_the_child_leaves(population, child, leaves):
    [new] = members(child)
    assert selection.replaced(members(*population), new, NSGA2, random.Random(1)) == leaves


def test_a_tie_for_worst_is_drawn_uniformly_with_the_runs_generator():
    population = members(P0, X, X, P3)  # X twice: the last front, equally crowded
    [child] = members(P1)
    outcomes = {selection.replaced(population, child, NSGA2, random.Random(s)) for s in range(40)}
    assert outcomes == {1, 2}
    again = [selection.replaced(population, child, NSGA2, random.Random(7)) for _ in range(3)]
    assert len(set(again)) == 1  # the same generator state, the same choice


def test_fitness_selection_replaces_uniformly_as_before():
    population = members(P0, P1, P2, P3)
    [child] = members(X)
    params = Params()
    assert selection.replaced(population, child, params, random.Random(5)) == random.Random(
        5
    ).randrange(4)
