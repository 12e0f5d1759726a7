"""The steady-state loop: invariants, determinism whatever the workers, breed_ahead."""

import hashlib
import random
import time
from dataclasses import astuple

import pytest

from gp.engine.init import initial_population
from gp.engine.jobs import Job, evaluation_seed
from gp.engine.operators import breed, replacement
from gp.engine.steady_state import run, start
from gp.engine.tree import text_of
from gp.errors import GPError
from primitives import primitive_set
from tests.gp.fakes import (
    MODES,
    CountingEvaluator,
    ObjectiveEvaluator,
    small_params,
    toy_fitness,
)


def evolve(params, evaluator=None):
    rng = random.Random(params.seed)
    state = start(params, rng)
    rows, sizes, next_numbers = [], [], []

    def record(row, result, state):
        rows.append(row)
        sizes.append(len(state.population))
        next_numbers.append((state.inserted, state.next_evaluation))

    final = run(params, evaluator or CountingEvaluator(), rng, state, record)
    return final, rows, sizes, next_numbers


@pytest.fixture
def small():
    return small_params()


def without_timing(rows):
    return [astuple(r)[:-2] for r in rows]


def test_population_is_constant_once_full_and_evaluations_are_counted_exactly(small):
    evaluator = CountingEvaluator()
    state, rows, sizes, _ = evolve(small, evaluator)
    assert sorted(evaluator.calls) == [r.evaluation for r in rows if r.flew]
    assert state.flights_saved == sum(not r.flew for r in rows) > 0
    assert [r.evaluation for r in rows] == list(range(small.evaluations))
    assert sizes == [min(i + 1, small.population) for i in range(small.evaluations)]
    assert len(state.population) == small.population
    assert state.inserted == state.next_evaluation == small.evaluations


def test_best_so_far_is_never_worse_and_is_the_running_minimum(small):
    state, rows, _, _ = evolve(small)
    best = [r.best_so_far for r in rows]
    assert best == [min(r.fitness for r in rows[: i + 1]) for i in range(len(rows))]
    assert state.best.fitness == best[-1]
    assert rows[state.best.evaluation].fitness == state.best.fitness


def test_population_mean_is_the_mean_of_the_members(small):
    state, rows, _, _ = evolve(small)
    assert rows[-1].population_mean == pytest.approx(
        sum(m.fitness for m in state.population) / small.population
    )


def test_evolution_improves_the_toy_fitness(small):
    _, rows, _, _ = evolve(small.replace(evaluations=400))
    assert rows[-1].population_mean < rows[small.population - 1].population_mean


@pytest.mark.parametrize("breed_ahead", [1, 3])
def test_same_seed_same_run_whatever_the_workers_and_finishing_order(small, breed_ahead):
    params = small.replace(breed_ahead=breed_ahead)
    _, one, _, _ = evolve(params.replace(workers=1))
    _, four, _, _ = evolve(params.replace(workers=4), CountingEvaluator(jitter=0.004))
    assert without_timing(one) == without_timing(four)
    _, other_seed, _, _ = evolve(params.replace(seed=1))
    assert without_timing(other_seed) != without_timing(one)


@pytest.mark.parametrize("breed_ahead", [1, 2, 5])
def test_child_i_is_bred_once_children_up_to_i_minus_breed_ahead_are_in(small, breed_ahead):
    _, _, _, next_numbers = evolve(small.replace(breed_ahead=breed_ahead))
    for inserted, next_evaluation in next_numbers:
        if inserted <= small.population:
            assert next_evaluation == small.population  # nothing bred before the first is full
        else:
            bred_before = inserted - 1  # breeding happened while inserted - 1 were in
            assert next_evaluation == min(small.evaluations, bred_before + breed_ahead)


@pytest.mark.parametrize("copy_fitness", [True, False])
def test_breed_ahead_one_is_the_plain_steady_state_loop(small, copy_fitness):
    """An independent, sequential reference of docs/model.md §9's loop gives the same rows:
    with copy_fitness (ECJ) a copy takes its parent's fitness and seed instead of flying."""
    params = small.replace(breed_ahead=1, copy_fitness=copy_fitness)
    _, rows, _, _ = evolve(params)
    rng = random.Random(params.seed)
    pset = primitive_set(params.primitive_set)
    trees = initial_population(pset, params.population, 2, 6, rng)
    seeds = [evaluation_seed(params.seed, i) for i in range(params.population)]
    fitness = [toy_fitness(t, seed) for t, seed in zip(trees, seeds, strict=True)]
    expected = list(zip(fitness, seeds, strict=True))
    for number in range(params.population, params.evaluations):
        child, _, copied = breed(trees, fitness, pset, params.breeding, rng)
        seed = evaluation_seed(params.seed, number)
        if copy_fitness and copied is not None:
            value, seed = fitness[copied], seeds[copied]
        else:
            value = toy_fitness(child, seed)
        index = replacement(params.population, rng)
        trees[index], fitness[index], seeds[index] = child, value, seed
        expected.append((value, seed))
    assert [(r.fitness, r.seed) for r in rows] == expected
    assert any(not r.flew for r in rows) == copy_fitness


def test_a_raising_evaluator_gives_the_worst_fitness_and_the_run_goes_on(small):
    state, rows, _, _ = evolve(small, CountingEvaluator(fail_every=10))
    failed = [r for r in rows if r.evaluation % 10 == 3]
    assert failed and all(r.fitness == small.worst_fitness for r in failed)
    assert state.failures == len(failed)
    assert len(rows) == small.evaluations


def test_each_evaluation_has_its_own_recorded_seed(small):
    _, rows, _, _ = evolve(small.replace(copy_fitness=False))
    assert [r.seed for r in rows] == [evaluation_seed(small.seed, r.evaluation) for r in rows]
    assert len({r.seed for r in rows}) == len(rows)


def test_evaluation_seeds_depend_on_run_seed_and_number_only():
    assert evaluation_seed(4357, 5) == evaluation_seed(4357, 5)
    assert evaluation_seed(4357, 5) != evaluation_seed(4358, 5)
    assert all(0 <= evaluation_seed(4357, i) < 2**31 - 2**16 for i in range(1000))
    assert isinstance(Job(0, ("unitVector",), evaluation_seed(1, 0)).seed, int)


# --- issue 12: the options beyond the thesis leave the default run as it was, bit for bit


def fingerprint(params):
    """A digest of everything a run decides: its rows, final population and generator."""
    rng = random.Random(params.seed)
    state = start(params, rng)
    rows = []
    run(params, CountingEvaluator(), rng, state, lambda row, result, s: rows.append(row))
    decided = [(r.evaluation, r.fitness, r.best_so_far, r.population_mean, r.depth, r.size,
                r.seed, r.origin) for r in rows]  # fmt: skip
    text = repr(decided) + repr([text_of(m.trees) for m in state.population])
    return hashlib.sha256((text + repr(rng.getstate())).encode()).hexdigest()[:16]


@pytest.mark.parametrize(
    ("changes", "digest"),
    [  # made with the engine before selection, objectives and islands were added; since
        # issue 33 (copies keep their parent's fitness, as in ECJ) with copy_fitness false
        ({}, "b605a3866fd4deb4"),
        ({"breed_ahead": 1}, "3384a7266b8b09e8"),
        ({"parsimony": True, "mutation_prob": 0.2, "crossover_prob": 0.7}, "cf393564752ba189"),
        # re-pinned when the size limit began to hold for the initial population too
        ({"max_size": 15, "seed": 7}, "0ca9ce3309beb9c2"),
    ],
)
def test_the_default_selection_and_one_island_run_exactly_as_before(small, changes, digest):
    assert fingerprint(small.replace(copy_fitness=False, **changes)) == digest


@pytest.mark.parametrize(
    ("changes", "digest"),
    [  # pinned when copies began to keep their parent's fitness (issue 33, ECJ's way)
        ({}, "4eb97d4582f5793a"),
        ({"breed_ahead": 1}, "4c99a162eeb9aa39"),
        ({"max_size": 15, "seed": 7}, "136b1b6bfc8443ea"),
    ],
)
def test_the_ecj_copy_rule_runs_as_pinned(small, changes, digest):
    assert fingerprint(small.replace(**changes)) == digest


@pytest.mark.parametrize("breed_ahead", [1, 3])
@pytest.mark.parametrize("mode", MODES)
def test_nsga2_and_islands_same_seed_same_run_whatever_the_workers(small, mode, breed_ahead):
    params = small.replace(breed_ahead=breed_ahead, **MODES[mode])
    _, one, _, _ = evolve(params.replace(workers=1), ObjectiveEvaluator())
    _, two, _, _ = evolve(params.replace(workers=2), ObjectiveEvaluator(jitter=0.004))
    assert without_timing(one) == without_timing(two)
    _, plain, _, _ = evolve(small.replace(breed_ahead=breed_ahead), ObjectiveEvaluator())
    assert [r.fitness for r in one] != [r.fitness for r in plain]  # the option did something
    _, other_seed, _, _ = evolve(params.replace(seed=1), ObjectiveEvaluator())
    assert without_timing(other_seed) != without_timing(one)


def test_nsga2_refuses_an_evaluator_that_reports_no_objectives(small):
    with pytest.raises(GPError, match="selection nsga2: expected the objectives of evaluation"):
        evolve(small.replace(selection="nsga2"), CountingEvaluator())


def test_rows_carry_the_objectives_and_a_failure_the_worst(small):
    _, rows, _, _ = evolve(small, ObjectiveEvaluator(fail_every=10))
    for row in rows:
        if row.evaluation % 10 == 3:
            assert row.objectives == (20.0, small.worst_fitness, small.worst_fitness, 0.0)
        else:
            assert len(row.objectives) == 4


class Overlapping(CountingEvaluator):
    """Says how many evaluations it takes at once (``threads``) and records how many ran
    together at most."""

    def __init__(self, threads):
        super().__init__(jitter=0.0)
        self.threads, self.running, self.most = threads, 0, 0

    def evaluate(self, job):
        with self.lock:
            self.running += 1
            self.most = max(self.most, self.running)
        try:
            time.sleep(0.02)
            return super().evaluate(job)
        finally:
            with self.lock:
                self.running -= 1


@pytest.mark.parametrize(("threads", "at_once"), [(1, 1), (3, 3), (None, 2)])
def test_an_evaluator_that_says_its_threads_gets_that_many_at_once(small, threads, at_once):
    params = small.replace(workers=2, breed_ahead=4, evaluations=30)  # None: one per worker
    evaluator = Overlapping(threads)
    _, rows, _, _ = evolve(params, evaluator)
    assert evaluator.most == at_once
    assert without_timing(rows) == without_timing(evolve(params)[1])  # and the same run


def test_the_file_evaluator_converts_the_next_while_each_worker_flies(tmp_path, small):
    from gp.evaluation.individual import FileEvaluator

    evaluator = FileEvaluator(tmp_path, small.replace(workers=3))
    assert evaluator.threads == 6 and CountingEvaluator().threads is None  # None: the workers
    evaluator.close()
