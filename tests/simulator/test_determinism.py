"""Seeded trials: the same call gives the same answer, and a trial in a batch equals it alone."""

import json

import pytest
from click.testing import CliRunner

from simulator.cli import main
from simulator.config import SimConfig
from simulator.controllers import load_controller
from simulator.maps import load_map
from simulator.trial import run_trials
from tests.simulator.conftest import controller_path

SHORT = SimConfig(time=15.0)


@pytest.mark.parametrize("controller", ["handcoded", controller_path("appendix_d")])
@pytest.mark.parametrize(
    ("search", "engine"), [("dense", "auto"), ("dense", "numpy"), ("kdtree", "auto")]
)
def test_a_trial_in_a_batch_equals_the_trial_alone(controller, search, engine):
    ctl, world = load_controller(controller), load_map("baseline")
    config = SHORT.replace(neighbour_search=search, engine=engine)
    batch = run_trials(ctl, world, config, 40, 3)
    alone = [run_trials(ctl, world, config, 40 + k, 1)[0] for k in range(3)]
    assert batch == alone
    assert len({r.fitness for r in batch}) == 3  # different starts, different flights


def test_dense_and_kdtree_searches_fly_the_same_trials():
    ctl, world = load_controller("handcoded"), load_map("map2")
    dense = run_trials(ctl, world, SHORT.replace(neighbour_search="dense"), 5, 2)
    tree = run_trials(ctl, world, SHORT.replace(neighbour_search="kdtree"), 5, 2)
    for a, b in zip(dense, tree, strict=True):
        assert (a.targets_reached, a.crashes) == (b.targets_reached, b.crashes)
        assert a.fitness == pytest.approx(b.fitness, rel=1e-9)


def test_the_same_command_twice_gives_identical_json():
    args = ["handcoded", "--map", "map3", "--trials", "2", "--seed", "9", "--time", "10", "--json"]
    first, second = CliRunner().invoke(main, args), CliRunner().invoke(main, args)
    assert first.exit_code == 0, first.output
    assert first.stdout == second.stdout
    assert [t["seed"] for t in json.loads(first.stdout)["trials"]] == [9, 10]
