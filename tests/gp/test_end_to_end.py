"""Real runs through the real convert and simulate programs and real files."""

import csv
import hashlib
import json
import math
import os
import random
import shlex
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gp.engine.init import initial_population
from gp.engine.operators import breed, replacement
from gp.engine.tree import to_sexpr
from gp.errors import GPError
from gp.evaluation.individual import FileEvaluator
from gp.evaluation.pool import ServerPool
from gp.params import Breeding, Params
from gp.run.runner import execute, new_run
from primitives import TERMINALS, primitive_set
from primitives.individual import individual_text
from tests.gp.run.test_resume import best_of, rows_without_timing

BIN = Path(sys.executable).parent
SMALL = ["--population", "6", "--evaluations", "16", "--trials", "2", "--set", "time=10"]


def gp_evolve(*args):
    done = subprocess.run(
        [str(BIN / "gp"), "evolve", *args, "--quiet"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    return done


def simulate_fitness(controller, seed, trials):
    args = [str(controller), "--map", "baseline", "--trials", str(trials), "--seed", str(seed)]
    args += ["--vehicles", "20", "--time", "10", "--json"]
    done = subprocess.run(
        [str(BIN / "simulate"), *args], capture_output=True, text=True, check=True
    )
    return json.loads(done.stdout)["fitness"]


@pytest.fixture(scope="module")
def real_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("e2e") / "run"
    gp_evolve(*SMALL, "--workers", "2", "--out", str(out))
    return out


def test_simulate_on_best_py_reproduces_the_recorded_best_fitness(real_run):
    summary = json.loads((real_run / "summary.json").read_text())
    fitness = simulate_fitness(real_run / "best.py", summary["best_seed"], 2)
    assert fitness == summary["best_fitness"]
    assert "--seed " + str(summary["best_seed"]) in summary["reproduce"]
    assert (real_run / "best.sexpr").read_text().strip() == summary["best_sexpr"]


def test_every_row_is_the_fitness_simulate_wrote_for_that_individual(real_run):
    with open(real_run / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [int(r["evaluation"]) for r in rows] == list(range(16))
    for row in rows:  # a copy flies nothing: its fitness and seed are its parent's
        flown = row if row["flew"] == "1" else next(r for r in rows if r["seed"] == row["seed"])
        report = real_run / "individuals" / f"ind-{int(flown['evaluation']):06d}.json"
        assert float(row["fitness"]) == json.loads(report.read_text())["fitness"]
    assert rows[9]["flew"] == "1"
    row = rows[9]  # one bred child, flown again from its own files
    controller = real_run / "individuals" / "ind-000009.py"
    assert simulate_fitness(controller, int(row["seed"]), 2) == float(row["fitness"])


@pytest.mark.slow  # two more real runs, about 10 s
@pytest.mark.parametrize("other", [["--workers", "1"], ["--workers", "2", "--pipeline", "process"]])
def test_one_worker_two_workers_and_the_process_pipeline_give_the_same_run(
    real_run, tmp_path, other
):
    gp_evolve(*SMALL, *other, "--out", str(tmp_path / "other"))
    assert rows_without_timing(tmp_path / "other") == rows_without_timing(real_run)
    assert best_of(tmp_path / "other") == best_of(real_run)


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_simulation_simulate_refuses_is_refused_before_the_run_starts(tmp_path):
    out = tmp_path / "run"
    done = subprocess.run(
        [str(BIN / "gp"), "evolve", "--population", "3", "--evaluations", "5", "--map",
         "no-such-map", "--out", str(out)], capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 1
    assert done.stderr.startswith("Error: simulate refuses the run's simulations: map ")
    assert "no-such-map" in done.stderr and "Traceback" not in done.stderr
    assert not out.exists()


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        pytest.param(["--map", "recon-square"], "primitive_set T0: its getTargetPosition is not "
                     "given by the recon mission of map recon-square: expected primitive_set "
                     "recon", marks=pytest.mark.slow),
        pytest.param(["--set", "primitive_set=recon"], "primitive_set recon: its "
                     "getNearestUnseen is not given by the targets mission of map baseline",
                     marks=pytest.mark.slow),  # each about 4 s
        pytest.param(["--set", "objectives=crashes,coverage", "--set", "selection=nsga2"],
                     "objectives: coverage is a recon mission's, and map baseline is of targets",
                     marks=pytest.mark.slow),
        pytest.param(["--map", "shifting-goals", "--set", "time=20"], "map shifting-goals: "
                     "events[0] at 50: expected events before the flight's end 20",
                     marks=pytest.mark.slow),
        # a guard mission's two teams as one swarm (issue 35): gp coevolve is the run
        pytest.param(["--map", "guard", "--set", "primitive_set=guard", "--set", "time=60",
                      "--set", "roles=10,10", "--set", "trees=2"],
                     "map guard: a guard mission's raiders and guards evolve against each "
                     "other: expected gp coevolve"),
    ],
)  # fmt: skip
def test_what_a_mission_cannot_give_is_refused_before_the_run_starts(tmp_path, settings, message):
    out = tmp_path / "run"
    done = subprocess.run(
        [str(BIN / "gp"), "evolve", "--population", "3", "--evaluations", "5", *settings,
         "--out", str(out)], capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert message in done.stderr
    assert not out.exists()


def failing_simulate(tmp_path, pattern):
    """A simulate that fails for controllers whose name matches ``pattern``."""
    script = tmp_path / "simulate"
    script.write_text(
        f'#!/bin/sh\ncase "$1" in {pattern}) echo "Error: made to fail" >&2; exit 1;; esac\n'
        f'exec {BIN / "simulate"} "$@"\n'
    )
    script.chmod(0o755)
    return str(script)


FAILING = Params(population=4, evaluations=8, trials=1, time=5.0, workers=1, pipeline="process")


@pytest.mark.slow  # a real run with failing simulations: about 12 s
def test_failing_simulations_get_the_worst_fitness_are_logged_and_the_run_goes_on(tmp_path):
    run_dir, state = new_run(tmp_path / "run", FAILING)
    simulate = failing_simulate(tmp_path, "*[13579].py")
    evaluator = FileEvaluator(run_dir.individuals, FAILING, ("convert", simulate))
    summary = execute(run_dir, FAILING, state, evaluator, show_progress=False)
    with open(run_dir.csv, newline="") as handle:
        fitnesses = [float(r["fitness"]) for r in csv.DictReader(handle)]
    assert [f == 1.0e12 for f in fitnesses] == [False, True] * 4
    log = run_dir.failures.read_text()
    assert log.count("simulate failed (exit 1)") == 4 and "made to fail" in log
    assert summary["failures"] == 4


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_run_whose_initial_population_all_fails_stops_with_an_error(tmp_path):
    run_dir, state = new_run(tmp_path / "run", FAILING)
    evaluator = FileEvaluator(run_dir.individuals, FAILING, ("convert", failing_simulate(
        tmp_path, "*")))  # fmt: skip
    with pytest.raises(GPError, match="all 4 evaluations of the initial population failed, "
                                      "the first with: simulate failed"):  # fmt: skip
        execute(run_dir, FAILING, state, evaluator, show_progress=False)


@pytest.mark.slow  # a real island run: about 12 s
def test_with_islands_the_initial_population_is_every_islands(tmp_path):
    params = FAILING.replace(population=2, islands=2)  # island 0: evaluations 0 and 1
    run_dir, state = new_run(tmp_path / "run", params)
    simulate = failing_simulate(tmp_path, "*[01].py")
    evaluator = FileEvaluator(run_dir.individuals, params, ("convert", simulate))
    summary = execute(run_dir, params, state, evaluator, show_progress=False)
    assert summary["failures"] == 2 and summary["evaluations"] == 8  # island 1 flew: it goes on


def engine_trees(seed, count=1):
    """Individuals of ``count`` trees as the engine makes them: an initial population, then
    bred children."""
    rng = random.Random(seed)
    pset = primitive_set("T0")
    trees = initial_population(pset, 12, 2, 6, rng, trees=count)
    fitnesses = [rng.random() for _ in trees]
    for _ in range(40):
        child, _, _ = breed(trees, fitnesses, pset, Breeding(mutation_prob=0.2), rng)
        index = replacement(len(trees), rng)
        trees[index], fitnesses[index] = child, rng.random()
    return trees


@pytest.fixture(scope="module")
def convert():
    """The real convert program (a server): gp reaches the converter only through it."""
    with ServerPool("convert", workers=1, timeout=60) as pool:
        yield pool


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32), st.sampled_from([1, 2, 3]))
def test_every_individual_the_engine_makes_converts_and_evaluates(
    convert, tmp_path_factory, seed, count
):
    sensors = np.random.default_rng(seed)
    s = types.SimpleNamespace(**{name: sensors.normal(size=(5, 3)) for name in TERMINALS})
    source = tmp_path_factory.mktemp("trees") / "tree.sexpr"
    for trees in engine_trees(seed, count):
        source.write_text(individual_text(trees))
        answer = convert.run([str(source)])
        assert answer.ok, answer.stderr
        module = types.ModuleType("controller")
        exec(answer.stdout, module.__dict__)  # noqa: S102 - our own converter's output
        if count == 1:
            assert to_sexpr(trees[0]) == module.SEXPR
            calls = [()]
        else:
            assert tuple(to_sexpr(t) for t in trees) == module.SEXPRS
            calls = [(role,) for role in range(count)]
        for role in calls:
            with np.errstate(all="ignore"):
                velocities = module.control(s, *role)
            assert np.shape(velocities) == (5, 3)


@pytest.mark.slow  # two real runs and their reproductions: about 8 s each
@pytest.mark.parametrize(
    ("preset", "ground"), [("thesis-test1", "penetrable"), ("thesis-test3", "solid")]
)
def test_an_initial_test_s_model_options_reach_simulate_and_reproduce(tmp_path, preset, ground):
    """Equation 31, the penetrable ground and the unlimited turns are what every evaluation
    flew, and the recorded reproduce line gives the recorded best."""
    out = tmp_path / "run"
    gp_evolve("--preset", preset, "--population", "6", "--evaluations", "10", "--out", str(out))
    summary = json.loads((out / "summary.json").read_text())
    flown = out / "individuals" / f"ind-{summary['best_evaluation']:06d}.json"
    config = json.loads(flown.read_text())["config"]
    assert (config["fitness"], config["ground"], config["time"]) == ("eq31", ground, 130.0)
    assert (config["max_turn"] == math.pi) == (ground == "penetrable")
    again = subprocess.run(
        [*shlex.split(summary["reproduce"]), "--json"], capture_output=True, text=True, check=True
    )
    assert json.loads(again.stdout)["fitness"] == summary["best_fitness"]


@pytest.mark.slow  # a real run and a reproduction: about 11 s
def test_a_run_of_two_trees_flies_its_roles_and_its_best_reproduces(tmp_path):
    """Individuals of two trees: each file holds both, each flight the roles, and the
    reproduce line (which passes the roles) gives the recorded best."""
    out = tmp_path / "run"
    gp_evolve(*SMALL, "--set", "trees=2", "--set", "roles=14,6", "--out", str(out))
    summary = json.loads((out / "summary.json").read_text())
    best = (out / "best.sexpr").read_text()
    assert best.startswith("Tree 0:\n") and "\nTree 1:\n" in best
    assert best.removesuffix("\n") == summary["best_sexpr"]
    flown = out / "individuals" / f"ind-{summary['best_evaluation']:06d}.json"
    assert json.loads(flown.read_text())["config"]["roles"] == [14, 6]
    assert "--set roles=14,6" in summary["reproduce"]
    again = subprocess.run(
        [*shlex.split(summary["reproduce"]), "--json"], capture_output=True, text=True, check=True
    )
    assert json.loads(again.stdout)["fitness"] == summary["best_fitness"]


@pytest.mark.slow  # a real run and a reproduction: about 7 s
def test_a_mission_run_selects_on_fuel_and_time_and_its_best_reproduces(tmp_path):
    """Issue 21: NSGA-II on crashes, fuel and completion time on a tracking mission with a
    fuel term in the fitness; evolution.csv and front.csv carry those objectives, each row
    the mean of what simulate wrote, and the reproduce line gives the recorded best."""
    out = tmp_path / "run"
    gp_evolve(
        *SMALL, "--map", "tracking-circle", "--set", "selection=nsga2",
        "--set", "objectives=crashes,fuel,completion_time",
        "--set", "fitness_terms=fuel=0.5", "--out", str(out),
    )  # fmt: skip
    with open(out / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert {"fuel", "completion_time"} <= set(rows[0]) and "target_dist" not in rows[0]
    with open(out / "front.csv", newline="") as handle:
        front = list(csv.DictReader(handle))
    assert front and {"crashes", "fuel", "completion_time"} <= set(front[0])
    row = rows[3]
    flown = json.loads((out / "individuals" / f"ind-{int(row['evaluation']):06d}.json").read_text())
    trials = flown["trials"]
    assert float(row["fuel"]) == sum(t["fuel"] for t in trials) / len(trials)
    assert flown["config"]["fuel_weight"] == 0.5 and flown["map"]["mission"] == "tracking"
    for t in trials:  # the fuel term is in each trial's fitness: C + D + A + CP (no factor) + it
        plain = t["center_dist"] + t["target_dist"] + t["away"] + t["crash_penalty"]
        assert t["fitness"] == pytest.approx(plain + 0.5 * t["fuel"], rel=1e-12)
    summary = json.loads((out / "summary.json").read_text())
    again = subprocess.run(
        [*shlex.split(summary["reproduce"]), "--json"], capture_output=True, text=True, check=True
    )
    assert json.loads(again.stdout)["fitness"] == summary["best_fitness"]


# --- issue 33: the thesis presets with the real programs, pinned before and after ECJ's copies

TINY_TEST5 = ["--preset", "thesis-test5", "--population", "8", "--evaluations", "24",
              "--trials", "2", "--set", "time=20", "--seed", "5", "--set", "validation_trials=0",
              "--workers", "2", "--quiet"]  # fmt: skip
OLD_COLUMNS = ("evaluation", "fitness", "best_so_far", "population_mean", "depth", "size",
               "seed", "origin", "island", "crashes", "center_dist", "target_dist",
               "targets_reached")  # fmt: skip


def run_digest(run: Path, columns) -> str:
    with open(run / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    names = columns or [c for c in rows[0] if c not in ("seconds", "sim_seconds")]
    text = repr([[r[c] for c in names] for r in rows]) + (run / "best.sexpr").read_text()
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@pytest.mark.slow  # two tiny real runs of the thesis-test5 preset: about 10 s
@pytest.mark.parametrize(
    ("changes", "columns", "digest"),
    [  # made with the code before issue 33 (083c6d8), over the columns it wrote
        (["--set", "copy_fitness=false"], OLD_COLUMNS, "b3e255ae49a7845a"),
        # pinned when copies began to keep their parent's fitness (ECJ), every column
        ([], None, "67813292606199c0"),
    ],
)
def test_the_thesis_preset_flies_as_pinned_before_and_after_ecjs_copies(
    tmp_path, changes, columns, digest
):
    out = tmp_path / "run"
    done = subprocess.run(
        [str(Path(sys.executable).parent / "gp"), "evolve", *TINY_TEST5, *changes, "--out",
         str(out)], capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert run_digest(out, columns) == digest


@pytest.mark.slow  # simulate compiles its kernels from nothing: 1-2 minutes
def test_a_first_run_on_a_cold_cache_is_the_run_a_warm_cache_gives(tmp_path):
    # the compile is done before the first evaluation is timed: with a time-out far below
    # a compile's, a run on an empty NUMBA_CACHE_DIR evolves as on a warm cache
    args = [*SMALL, "--timeout", "20", "--set", "validation_trials=0"]
    cold_env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    cold = subprocess.run(
        [str(BIN / "gp"), "evolve", *args, "--out", str(tmp_path / "cold")],
        capture_output=True, text=True, env=cold_env,
    )  # fmt: skip
    assert cold.returncode == 0, cold.stderr
    assert "gp: simulate compiles its kernels, once, before the first evaluation" in cold.stderr
    assert "gp: simulate's kernels compiled in" in cold.stderr  # said in a log too
    gp_evolve(*args, "--out", str(tmp_path / "warm"))
    assert rows_without_timing(tmp_path / "cold") == rows_without_timing(tmp_path / "warm")
    assert json.loads((tmp_path / "cold" / "summary.json").read_text())["failures"] == 0
