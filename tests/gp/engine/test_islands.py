"""The island model: which island each evaluation belongs to, migration by hand, a run."""

import random

import pytest

from gp.engine import islands
from gp.engine.population import Member
from gp.engine.steady_state import run, start
from gp.params import Params
from tests.gp.fakes import CountingEvaluator, ObjectiveEvaluator

TWO = Params(population=3, islands=2, evaluations=20, migration_interval=4, migrants=1)


@pytest.mark.parametrize(
    ("evaluation", "island"),
    [(0, 0), (2, 0), (3, 1), (5, 1), (6, 0), (7, 1), (8, 0), (19, 1)],
)
def test_initial_members_by_blocks_then_children_in_turn(evaluation, island):
    assert islands.island_of(evaluation, TWO) == island


@pytest.mark.parametrize(
    ("params", "inserted", "due"),
    [
        (TWO, 6, False),  # the initial populations are in: nothing bred yet
        (TWO, 9, False),
        (TWO, 10, True),  # 4 children since
        (TWO, 14, True),
        (Params(population=3, evaluations=20, migration_interval=4), 10, False),  # one island
    ],
)
def test_migration_is_due_every_interval_of_children(params, inserted, due):
    assert islands.migration_due(inserted, params) is due


def population(*fitnesses):
    return [Member((f"t{i}",), f, i, i, (f, 0.0, 0.0, 0.0)) for i, f in enumerate(fitnesses)]


def test_each_islands_best_replace_random_members_of_the_next_chosen_before_any_arrives():
    params = Params(population=3, islands=3, evaluations=20, migrants=1)
    #                      island 0       island 1       island 2
    members = population(5.0, 1.0, 9.0, 7.0, 8.0, 6.0, 4.0, 3.0, 2.0)
    rng = random.Random(11)
    expected = random.Random(11)
    places = [expected.sample(range(3), 1)[0] for _ in range(3)]  # 0 -> 1, 1 -> 2, 2 -> 0
    islands.migrate(members, params, rng)
    assert rng.getstate() == expected.getstate()
    # island 0's best (t1) goes to island 1, island 1's best (t5, not the newcomer t1) to
    # island 2, island 2's best (t8) to island 0
    assert members[3 + places[0]].trees == ("t1",)
    assert members[6 + places[1]].trees == ("t5",)
    assert members[0 + places[2]].trees == ("t8",)
    replaced = {3 + places[0], 6 + places[1], places[2]}
    untouched = [m.trees[0] for i, m in enumerate(members) if i not in replaced]
    assert untouched == [f"t{i}" for i in range(9) if i not in replaced]


@pytest.mark.parametrize(("selection", "migrants"), [("fitness", 2), ("nsga2", 2), ("fitness", 0)])
def test_two_emigrants_replace_two_distinct_members(selection, migrants):
    params = Params(population=4, islands=2, evaluations=20, migrants=migrants,
                    selection=selection)  # fmt: skip
    members = population(4.0, 3.0, 2.0, 1.0, 10.0, 11.0, 12.0, 13.0)
    islands.migrate(members, params, random.Random(3))
    arrived_at_1 = [m.trees[0] for m in members[4:] if m.trees[0] in ("t2", "t3")]
    assert sorted(arrived_at_1) == (["t2", "t3"] if migrants else [])
    arrived_at_0 = [m.trees[0] for m in members[:4] if m.trees[0] in ("t4", "t5")]
    assert sorted(arrived_at_0) == (["t4", "t5"] if migrants else [])


def evolve(params, evaluator):
    """The run's rows, and the population as it stood after each insertion."""
    rng = random.Random(params.seed)
    state = start(params, rng)
    rows, snapshots = [], []

    def record(row, result, state):
        rows.append(row)
        snapshots.append(list(state.population))

    run(params, evaluator, rng, state, record)
    return rows, snapshots


class Recording(ObjectiveEvaluator):
    """Keeps every evaluated tree by its evaluation number."""

    def __init__(self):
        super().__init__()
        self.trees = {}

    def evaluate(self, job):
        self.trees[job.evaluation] = job.trees
        return super().evaluate(job)


REPRODUCTION = Params(population=8, islands=3, evaluations=120, trials=1, workers=2,
                      crossover_prob=0.0, reproduction_prob=1.0, breed_ahead=1,
                      migration_interval=10, migrants=2,
                      copy_fitness=False)  # fmt: skip
# (copy_fitness false: every child flies, so the evaluator sees each)


@pytest.mark.parametrize("selection", ["fitness", "nsga2"])
def test_a_child_is_bred_from_its_own_islands_members_and_migrants_arrive(selection):
    params = REPRODUCTION.replace(selection=selection)
    evaluator = Recording()
    rows, snapshots = evolve(params, evaluator)
    total = params.total_population
    assert [r.island for r in rows] == [islands.island_of(r.evaluation, params) for r in rows]
    for row in rows[total:]:
        before = snapshots[row.evaluation - 1]  # breed_ahead 1: bred once the one before was in
        own = islands.members(before, row.island, params)
        child = evaluator.trees[row.evaluation]
        assert child in [m.trees for m in own]  # reproduction copies a parent of its island
    final = snapshots[-1]
    strangers = [
        m for k in range(params.islands) for m in islands.members(final, k, params)
        if islands.island_of(m.evaluation, params) != k
    ]  # fmt: skip
    assert strangers  # members that migrated


def test_one_island_is_the_single_population():
    params = Params(population=20, evaluations=80, trials=1, workers=2)
    rows, _ = evolve(params, CountingEvaluator())
    assert {r.island for r in rows} == {0}
