"""The champion: the archive's best programs flown on set A, the best reported on set B."""

import json
from pathlib import Path

import pytest

from gp.engine.jobs import evaluation_seed
from gp.engine.memory import ProgramRecord, add_flight
from gp.engine.population import Member, State
from gp.engine.tree import parse_trees
from gp.evaluation.champion import choose
from gp.evaluation.programs import Answer
from gp.evaluation.validate import validation_seed
from gp.params import Params

PARAMS = Params(trials=2, validation_trials=6, champions=3, champion_trials=4, workers=2)
EVALUATIONS = 40


class FakeSimulate:
    """Each module's true fitness (its file's number) plus the seed's last digit: what a
    simulate --json call of those trials reports. Records every call."""

    def __init__(self, true: dict[str, float], failing: str = ""):
        self.true, self.failing, self.calls = true, failing, []

    def __call__(self, args, timeout):
        module, seed, trials = Path(args[0]).name, int(arg(args, "--seed")), arg(args, "--trials")
        self.calls.append((module, seed, int(trials)))
        if module == self.failing:
            return Answer(1, "", "simulate: broken")
        fitness = [self.true[module] + (seed + k) % 10 for k in range(int(trials))]
        return Answer(0, json.dumps({"trials": [{"fitness": f} for f in fitness]}), "")


def arg(args, name):
    return args[args.index(name) + 1]


def archive(in_run: dict[int, float]) -> State:
    """A finished run's state: one program per first evaluation, in-run fitness given."""
    programs = {}
    for evaluation, fitness in in_run.items():
        record = programs[f"p{evaluation}"] = ProgramRecord(first_evaluation=-1, evaluations=1)
        add_flight(record, evaluation, evaluation_seed(1, evaluation), fitness, ())
    best_evaluation = min(in_run, key=in_run.get)
    best = Member(parse_trees("unitVector"), in_run[best_evaluation], best_evaluation, 0,
                  program=f"p{best_evaluation}")  # fmt: skip
    return State(population=[best], pending=[], next_evaluation=EVALUATIONS,
                 inserted=EVALUATIONS, best=best, programs=programs)  # fmt: skip


@pytest.mark.parametrize(
    ("in_run", "true", "champion", "rank"),
    [
        # the in-run best (evaluation 3) is a lucky draw: program 7 is better on fresh trials
        ({3: 10.0, 7: 20.0, 9: 30.0, 12: 40.0}, {3: 500.0, 7: 100.0, 9: 300.0}, 7, 2),
        # the in-run best is the best: the champion is the best of run
        ({3: 10.0, 7: 20.0}, {3: 100.0, 7: 300.0}, 3, 1),
    ],
)
def test_the_champion_is_the_best_of_the_candidates_on_set_a(tmp_path, in_run, true, champion,
                                                             rank):  # fmt: skip
    simulate = FakeSimulate({f"ind-{e:06d}.py": v for e, v in true.items()})
    validated = {"validated_fitness": 1.0, "validated_std": 0.5, "validated_min": 0.0,
                 "validated_max": 2.0}  # fmt: skip
    chosen = choose(tmp_path, archive(in_run), PARAMS, validated, simulate)
    fields = chosen.fields
    assert (chosen.evaluation, fields["champion_rank"]) == (champion, rank)
    assert [row["evaluation"] for row in chosen.candidates] == sorted(in_run)[:3]
    a_seed, b_seed = fields["champion_selection_seed"], fields["champion_seed"]
    # the trials that chose it (params' champion_trials), and those of its figure
    assert (fields["champion_selection_trials"], fields["champion_fitness_trials"]) == (4, 6)
    assert "champion_trials" not in fields  # params.toml's name, of another meaning
    assert b_seed == validation_seed(PARAMS.seed, EVALUATIONS, PARAMS.trials, 6)
    assert not set(range(a_seed, a_seed + 4)) & set(range(b_seed, b_seed + 6))
    on_a = {}  # each module's trials of set A (flown in workers' chunks)
    for module, seed, count in simulate.calls:
        if a_seed <= seed < a_seed + 4:
            on_a[module] = on_a.get(module, []) + list(range(seed, seed + count))
    assert len(on_a) == len(chosen.candidates)  # every candidate on the same set A
    assert all(sorted(seeds) == list(range(a_seed, a_seed + 4)) for seeds in on_a.values())
    if rank == 1:  # the best of run's program: its validation's figures, not flown again
        assert fields["champion_fitness"] == 1.0
        assert not [c for c in simulate.calls if c[1] == b_seed]
    else:  # flown on set B: its true fitness plus B's seeds' noise
        expected = [true[champion] + (b_seed + k) % 10 for k in range(6)]
        assert fields["champion_fitness"] == sum(expected) / 6


def test_a_candidate_that_cannot_fly_says_why_and_the_run_stands(tmp_path):
    simulate = FakeSimulate({"ind-000003.py": 1.0, "ind-000007.py": 2.0}, "ind-000007.py")
    chosen = choose(tmp_path, archive({3: 10.0, 7: 20.0}), PARAMS, None, simulate)
    assert chosen.evaluation is None and chosen.fields["champion_fitness"] is None
    assert "simulate: broken" in chosen.fields["champion_failure"]


def test_a_run_whose_programs_all_failed_has_no_champion(tmp_path):
    state = archive({3: 10.0})
    state.programs["p3"] = ProgramRecord(first_evaluation=-1, evaluations=1)  # never flew
    chosen = choose(tmp_path, state, PARAMS, None, FakeSimulate({}))
    assert chosen.fields["champion_failure"] == "no program of the run flew without failing"
