"""The coevolution loop and its rules of opponents (docs/model.md §9, Coevolution)."""

import copy
import dataclasses
import math
import random

import numpy as np
import pytest

from gp.engine import coevolution, opponents
from gp.engine.coevolution import (
    TEAM_OBJECTIVES,
    CoState,
    Flight,
    begin,
    next_side,
    run,
    side_params,
)
from gp.engine.opponents import Opponent, choose
from gp.engine.tree import trees_size
from gp.params import Params


def coevo_params(**changes):
    base = Params(primitive_set="guard", population=6, evaluations=30, trials=1, vehicles=4,
                  roles=(2, 2), breed_ahead=1, opponent_k=2, hall_of_fame=2, workers=2,
                  champion_trials=1)  # fmt: skip
    return base.replace(**changes)


class ToyEncounters:
    """Both teams' fitness a function of the two trees and the seed; records encounters."""

    threads = 2

    def __init__(self, fail=lambda encounter: False):
        self.flown = []
        self.fail = fail

    def fly(self, encounter):
        self.flown.append(encounter)
        if self.fail(encounter):
            return Flight((0.0, 0.0), failure="toy failure")
        raider, guard = (trees_size((t,)) for t in encounter.trees)
        noise = (encounter.seed % 7) / 10
        return Flight((abs(raider - 9) + guard / 10 + noise, abs(guard - 5) + raider / 10))

    def close(self, now=False):
        pass


def evolved(params, evaluator=None):
    state = begin(params, random.Random(params.seed))
    rows = []
    rng = random.Random()
    rng.setstate(state.rng_state)
    on_insert = lambda side, row, result, state: rows.append((side, row))  # noqa: E731
    run(params, evaluator or ToyEncounters(), rng, state, on_insert)
    return state, rows


MEMBERS = [((f"t{i}",), float(f), i) for i, f in enumerate([5.0, 2.0, 7.0, 2.0, 9.0])]


@pytest.mark.parametrize(
    ("scheme", "k", "judged", "kinds"),
    [
        ("elite+random", 2, True, ["elite", "random", "random", "hall"]),
        ("elite+random", 0, True, ["elite", "hall"]),
        ("elite", 3, True, ["elite", "hall"]),  # k unused: only the elite
        ("random", 2, True, ["random", "random", "hall"]),
        ("elite+random", 2, False, ["random", "random", "random", "hall"]),  # none judged yet
    ],
)
def test_the_opponents_are_the_scheme_s(scheme, k, judged, kinds):
    hall = [Opponent(("h",), "hall", 99)]
    chosen = choose(scheme, k, MEMBERS, hall, np.random.default_rng(0), judged)
    assert [o.kind for o in chosen] == kinds
    drawn = [o.evaluation for o in chosen if o.kind == "random"]
    assert len(set(drawn)) == len(drawn)  # drawn without replacement


def test_the_elite_is_the_lowest_fitness_the_earlier_of_a_tie():
    chosen = choose("elite", 0, MEMBERS, [], np.random.default_rng(0))
    assert chosen[0].evaluation == 1


def test_an_evaluation_s_opponents_are_a_function_of_the_seed_side_and_number():
    def drawn(seed, side, number):
        rng = opponents.opponent_rng(seed, side, number)
        return [o.evaluation for o in choose("random", 3, MEMBERS, [], rng)]

    assert drawn(1, 0, 7) == drawn(1, 0, 7)
    assert {tuple(drawn(1, s, n)) for s in (0, 1) for n in range(6)} != {tuple(drawn(1, 0, 7))}


def test_the_sides_alternate_and_share_the_evaluations():
    params = coevo_params(evaluations=13)
    assert [side_params(params, s).evaluations for s in (0, 1)] == [7, 6]
    state, rows = evolved(params)
    assert [side for side, _ in rows] == [0, 1] * 6 + [0]
    assert [s.inserted for s in state.sides] == [7, 6]
    assert next_side(params, state) is None


def test_each_generation_and_the_last_evaluation_give_a_champion():
    params = coevo_params(evaluations=30)  # 15 a side of 6: generations end at 6, 12, 15
    state, _ = evolved(params)
    assert [len(c) for c in state.champions] == [3, 3]
    for side, champions in enumerate(state.champions):
        last = champions[-1]
        assert last.fitness == min(m.fitness for m in state.sides[side].population)


def test_a_child_meets_the_elite_k_random_and_the_other_s_hall():
    params = coevo_params()
    toy = ToyEncounters()
    evolved(params, toy)
    by_evaluation = {}
    for encounter in toy.flown:
        by_evaluation.setdefault(encounter.folder, []).append(encounter)
    initial = by_evaluation["raiders/encounters/e000000"]
    assert len(initial) == 1 + 2  # k + 1 drawn at random: no one is judged yet
    late = by_evaluation["raiders/encounters/e000014"]
    assert len(late) == 1 + 2 + 2  # elite, k, a hall of two
    assert len({e.seed for e in late}) == 1  # one evaluation's encounters: the same starts


def test_a_run_is_a_function_of_its_parameters_and_seed():
    params = coevo_params()
    first, rows = evolved(params)
    again, rows_again = evolved(params.replace(workers=1))
    strip = [(side, row.evaluation, row.fitness, row.program) for side, row in rows]
    assert strip == [(side, r.evaluation, r.fitness, r.program) for side, r in rows_again]
    other, other_rows = evolved(params.replace(seed=params.seed + 1))
    assert [r.program for _, r in other_rows] != [r.program for _, r in rows]


def test_a_failed_encounter_fails_only_the_evaluated_side_s_member():
    params = coevo_params()
    state = begin(params, random.Random(params.seed))
    rng = random.Random()
    rng.setstate(state.rng_state)
    with coevolution.ThreadPoolExecutor(2) as executor:
        for _ in range(2 * params.population + 2):  # both initial populations and a child
            coevolution.step(params, ToyEncounters(), executor, rng, state,
                             next_side(params, state))  # fmt: skip
        guards_before = copy.deepcopy(state.sides[1])
        failing = ToyEncounters(fail=lambda encounter: True)
        row, result = coevolution.step(params, failing, executor, rng, state, 0)
    assert not result.ok and "toy failure" in result.failure
    assert row.fitness == params.worst_fitness
    assert state.sides[0].failures == 1
    assert state.sides[1] == guards_before  # the opponents' records are untouched


class JudgedOnly(ToyEncounters):
    """ToyEncounters answering as a cluster worker does: the judged side's figure alone."""

    def fly(self, encounter):
        flight = super().fly(encounter)
        if encounter.judged is None:
            return flight
        figures = [math.nan, math.nan]
        figures[encounter.judged] = flight.fitness[encounter.judged]
        return Flight((figures[0], figures[1]), failure=flight.failure)


def test_an_evaluation_reads_its_own_side_s_figure_only():
    params = coevo_params()
    judged = JudgedOnly()
    _, rows = evolved(params, judged)
    _, both = evolved(params)
    assert [(s, r.evaluation, r.fitness, r.program) for s, r in rows] == [
        (s, r.evaluation, r.fitness, r.program) for s, r in both
    ]
    assert {e.judged for e in judged.flown} == {0, 1}
    assert all(e.judged == int(e.folder.startswith("guards/")) for e in judged.flown)


def test_the_initial_populations_are_founded_raiders_first():
    state = begin(coevo_params(), random.Random(4357))
    assert isinstance(state, CoState)
    assert [len(s.pending) for s in state.sides] == [6, 6]
    assert state.sides[0].pending[0].seed != state.sides[1].pending[0].seed


class WithObjectives(ToyEncounters):
    """The toy's figures, and the judged team's objectives: its tree's size and the seed."""

    def fly(self, encounter):
        flight = super().fly(encounter)
        size = trees_size((encounter.trees[encounter.judged or 0],))
        return dataclasses.replace(flight, objectives=(size, encounter.seed % 5, 0.0, 1.0))


def test_an_evaluation_s_objectives_are_the_means_over_its_encounters():
    state, rows = evolved(coevo_params(), WithObjectives())
    for side, row in rows:
        assert len(row.objectives) == len(TEAM_OBJECTIVES), (side, row)
        assert row.objectives[0] == row.size and row.objectives[3] == 1.0  # its own tree's
    assert all(m.objectives for s in state.sides for m in s.population)
    _, plain = evolved(coevo_params())  # flights without objectives: rows without them
    assert {row.objectives for _, row in plain} == {()}
