"""Real runs through the real convert and simulate programs and real files."""

import csv
import json
import random
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gp.init import initial_population
from gp.operators import Breeding, breed, replacement
from gp.pool import ServerPool
from gp.tree import to_sexpr
from primitives import TERMINALS, primitive_set
from tests.gp.test_resume import best_of, rows_without_timing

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
    for row in rows:
        report = real_run / "individuals" / f"ind-{int(row['evaluation']):06d}.json"
        assert float(row["fitness"]) == json.loads(report.read_text())["fitness"]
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


def test_failing_simulations_get_the_worst_fitness_are_logged_and_the_run_goes_on(tmp_path):
    out = tmp_path / "run"
    gp_evolve("--population", "3", "--evaluations", "5", "--trials", "1", "--map", "no-such-map",
              "--workers", "1", "--out", str(out))  # fmt: skip
    with open(out / "evolution.csv", newline="") as handle:
        fitnesses = [float(r["fitness"]) for r in csv.DictReader(handle)]
    assert fitnesses == [1.0e12] * 5
    log = (out / "failures.log").read_text()
    assert log.count("simulate failed (exit 1)") == 5
    assert "no-such-map" in log  # the simulator's own message
    assert json.loads((out / "summary.json").read_text())["failures"] == 5


def engine_trees(seed):
    """Trees as the engine makes them: an initial population, then bred children."""
    rng = random.Random(seed)
    pset = primitive_set("T0")
    trees = initial_population(pset, 12, 2, 6, rng)
    fitnesses = [rng.random() for _ in trees]
    for _ in range(40):
        child, _ = breed(trees, fitnesses, pset, Breeding(mutation_prob=0.2), rng)
        index = replacement(len(trees), rng)
        trees[index], fitnesses[index] = child, rng.random()
    return trees


@pytest.fixture(scope="module")
def convert():
    """The real convert program (a server): gp reaches the converter only through it."""
    with ServerPool("convert", workers=1, timeout=60) as pool:
        yield pool


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32))
def test_every_tree_the_engine_makes_converts_and_evaluates(convert, tmp_path_factory, seed):
    sensors = np.random.default_rng(seed)
    s = types.SimpleNamespace(**{name: sensors.normal(size=(5, 3)) for name in TERMINALS})
    source = tmp_path_factory.mktemp("trees") / "tree.sexpr"
    for tree in engine_trees(seed):
        source.write_text(to_sexpr(tree) + "\n")
        answer = convert.run([str(source)])
        assert answer.ok, answer.stderr
        module = types.ModuleType("controller")
        exec(answer.stdout, module.__dict__)  # noqa: S102 - our own converter's output
        assert to_sexpr(tree) == module.SEXPR
        with np.errstate(all="ignore"):
            velocities = module.control(s)
        assert np.shape(velocities) == (5, 3)
