"""Issue 33's options of the search: copies that keep their parent's fitness (ECJ), program
memory, clone retries, tournament-worst replacement, and the run's archive of programs."""

import random
import threading
from collections import defaultdict

import pytest

from gp.engine.jobs import FunctionEvaluator, Job, Result, evaluation_seed
from gp.engine.memory import ProgramRecord, add_flight, best_programs
from gp.engine.operators import worst_of
from gp.engine.steady_state import run, start
from gp.engine.tree import program_id
from tests.gp.fakes import small_params, toy_fitness


class Recording(FunctionEvaluator):
    """toy_fitness, keeping each flown job (thread-safe)."""

    def __init__(self):
        super().__init__(toy_fitness)
        self.jobs: dict[int, Job] = {}
        self.lock = threading.Lock()

    def evaluate(self, job: Job) -> Result:
        with self.lock:
            self.jobs[job.evaluation] = job
        return super().evaluate(job)


def evolve(params):
    rng = random.Random(params.seed)
    state = start(params, rng)
    rows = []
    evaluator = Recording()
    run(params, evaluator, rng, state, lambda row, result, s: rows.append(row))
    return state, rows, evaluator


@pytest.fixture
def small():
    return small_params().replace(evaluations=160)


def draws(rows, evaluator):
    """Each program's flights' fitnesses, in evaluation order."""
    flown = defaultdict(list)
    for row in rows:
        if row.flew:
            flown[row.program].append(toy_fitness(evaluator.jobs[row.evaluation].trees, row.seed))
    return flown


def test_rows_name_the_program_whether_it_is_new_and_the_distinct_count(small):
    state, rows, evaluator = evolve(small)
    seen = set()
    for row in rows:
        assert row.novel == (row.program not in seen)
        seen.add(row.program)
    flown = [r for r in rows if r.flew]
    assert all(r.program == program_id(evaluator.jobs[r.evaluation].trees) for r in flown)
    assert rows[-1].distinct == len({m.program for m in state.population})
    assert set(state.programs) == seen
    assert sum(record.evaluations for record in state.programs.values()) == len(rows)


def test_a_copy_takes_its_parents_fitness_and_seed_and_does_not_fly(small):
    state, rows, evaluator = evolve(small.replace(reproduction_prob=0.5, crossover_prob=0.5))
    copies = [r for r in rows if not r.flew]
    assert copies and all(r.origin in ("reproduction", "crossover") for r in copies)
    assert state.flights_saved == len(copies) == len(rows) - len(evaluator.jobs)
    for row in copies:  # the parent's own flight: same program, seed and fitness
        parent = next(r for r in rows if r.flew and r.seed == row.seed)
        assert (parent.program, parent.fitness) == (row.program, row.fitness)


@pytest.mark.parametrize("breed_ahead", [1, 4])
def test_program_memory_gives_every_member_the_mean_of_all_its_programs_trials(small, breed_ahead):
    params = small.replace(program_memory=True, breed_ahead=breed_ahead, reproduction_prob=0.5,
                           crossover_prob=0.5)  # fmt: skip
    state, rows, evaluator = evolve(params)
    flown = draws(rows, evaluator)
    assert all(r.flew for r in rows)  # no memory_trials: every clone flies new trials
    assert max(len(values) for values in flown.values()) > 3  # clones were flown again
    for member in state.population:
        values = flown[member.program]
        assert member.fitness == sum(values) / len(values)
    for name, record in state.programs.items():
        assert (record.flights, record.fitness_sum) == (len(flown[name]), sum(flown[name]))


def test_memory_trials_stops_flying_a_program_that_has_them(small):
    params = small.replace(program_memory=True, memory_trials=3, breed_ahead=1, trials=1,
                           reproduction_prob=0.5, crossover_prob=0.5)  # fmt: skip
    state, rows, evaluator = evolve(params)
    flown = draws(rows, evaluator)
    assert max(len(values) for values in flown.values()) == 3  # never a fourth flight
    remembered = [r for r in rows if not r.flew]
    assert remembered and state.flights_saved == len(remembered)
    for row in remembered:  # the mean of its three flights
        assert row.fitness == sum(flown[row.program]) / 3


def population_duplicates(params):
    state, _, _ = evolve(params)
    return len(state.population) - len({m.program for m in state.population})


def test_clone_retries_keep_the_population_more_diverse(small):
    converging = small.replace(reproduction_prob=0.5, crossover_prob=0.5, evaluations=300)
    assert population_duplicates(converging.replace(clone_retries=100)) < population_duplicates(
        converging
    )


def test_clone_retries_zero_is_the_run_without_them(small):
    rows_a = evolve(small)[1]
    rows_b = evolve(small.replace(clone_retries=0))[1]
    assert [(r.program, r.fitness) for r in rows_a] == [(r.program, r.fitness) for r in rows_b]


@pytest.mark.parametrize(
    ("fitnesses", "size", "expected"),
    [
        ([1.0, 5.0, 3.0], 200, 1),  # drawn often enough, the worst is always found
        ([2.0, 2.0], 50, 0),  # ties: the first drawn (index 0 or 1 both worst; first kept)
        ([7.0], 3, 0),
    ],
)
def test_worst_of_returns_the_worst_drawn(fitnesses, size, expected):
    found = worst_of(fitnesses, size, random.Random(1))
    assert fitnesses[found] == max(fitnesses)
    if len(set(fitnesses)) == len(fitnesses):
        assert found == expected


def test_tournament_worst_keeps_the_best_of_run_in_the_population(small):
    state, rows, _ = evolve(small.replace(replacement="tournament-worst", evaluations=300))
    assert state.best.program in {m.program for m in state.population}
    uniform, _, _ = evolve(small.replace(evaluations=300))
    worst = max(m.fitness for m in state.population)
    assert worst < max(m.fitness for m in uniform.population)


@pytest.mark.parametrize(
    ("records", "count", "expected"),
    [
        ({"a": (3, [5.0, 7.0]), "b": (1, [4.0]), "c": (2, [9.0])}, 2, ["b", "a"]),
        ({"a": (3, [5.0]), "b": (1, [5.0])}, 5, ["b", "a"]),  # ties: the earlier flight
        ({"a": (0, []), "b": (1, [8.0])}, 5, ["b"]),  # a never flew (it failed): not counted
    ],
)
def test_the_archive_ranks_programs_by_the_mean_of_their_flights(records, count, expected):
    programs = {}
    for name, (first, values) in records.items():
        record = programs[name] = ProgramRecord(first_evaluation=-1, evaluations=len(values))
        for i, value in enumerate(values):
            add_flight(record, first + i, evaluation_seed(1, first + i), value, ())
        if not values:
            record.first_evaluation = first
    assert best_programs(programs, count) == expected


MEMORY = {"program_memory": True, "memory_trials": 3, "replacement": "tournament-worst",
          "crossover_prob": 0.8, "reproduction_prob": 0.1, "mutation_prob": 0.1,
          "breed_ahead": 1}  # fmt: skip


def test_under_program_memory_the_best_so_far_never_rises(small):
    """The best of run is its member as inserted: later means of its program (every copy of
    it flown again) do not move it (found by an adversarial test)."""
    _, rows, _ = evolve(small.replace(**MEMORY, evaluations=200))
    assert all(b.best_so_far <= a.best_so_far for a, b in zip(rows, rows[1:], strict=False))
    assert any(r.flew and not r.novel for r in rows)  # programs were flown again


@pytest.mark.parametrize("stop", range(21, 80, 2))
def test_a_checkpoint_of_program_memory_resumes_to_the_same_rows(tmp_path, small, stop):
    from gp.run import checkpoint

    params = small.replace(**MEMORY, evaluations=80)
    _, whole, _ = evolve(params)
    rng = random.Random(params.seed)
    state, rows = start(params, rng), []
    keep = lambda row, result, s: rows.append(row)  # noqa: E731
    run(params.replace(evaluations=stop), Recording(), rng, state, keep)
    state.rng_state = rng.getstate()
    checkpoint.save(tmp_path / "checkpoint.json", state, params)
    state = checkpoint.load(tmp_path / "checkpoint.json").state
    rng = random.Random()
    rng.setstate(state.rng_state)
    run(params, Recording(), rng, state, keep)
    assert rows == whole
