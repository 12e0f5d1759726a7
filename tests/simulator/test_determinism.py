"""Seeded trials: the same call gives the same answer, a trial in a batch equals it alone,
and both pair searches fly the same bits."""

import json

import pytest
from click.testing import CliRunner

from simulator.cli import main
from simulator.config import SimConfig
from simulator.loading import load_controller
from simulator.maps import load_map
from simulator.trial import run_trials
from tests.simulator.conftest import controller_path

SHORT = SimConfig(time=15.0)


@pytest.mark.parametrize("controller", ["handcoded", controller_path("appendix_d")])
@pytest.mark.parametrize("search", ["all", "grid"])
def test_a_trial_in_a_batch_equals_the_trial_alone(controller, search):
    ctl, world = load_controller(controller), load_map("baseline")
    config = SHORT.replace(pair_search=search)
    batch = run_trials(ctl, world, config, 40, 3)
    alone = [run_trials(ctl, world, config, 40 + k, 1)[0] for k in range(3)]
    assert batch == alone
    assert len({r.fitness for r in batch}) == 3  # different starts, different flights


@pytest.mark.parametrize("controller", ["handcoded-unit", controller_path("appendix_d")])
def test_both_pair_searches_fly_the_same_bits(controller):
    ctl, world = load_controller(controller), load_map("map2")
    every = run_trials(ctl, world, SHORT.replace(pair_search="all"), 5, 2)
    grid = run_trials(ctl, world, SHORT.replace(pair_search="grid"), 5, 2)
    assert every == grid


def test_the_same_command_twice_gives_identical_json():
    args = ["handcoded", "--map", "map3", "--trials", "2", "--seed", "9", "--time", "10", "--json"]
    first, second = CliRunner().invoke(main, args), CliRunner().invoke(main, args)
    assert first.exit_code == 0, first.output
    assert first.stdout == second.stdout
    assert [t["seed"] for t in json.loads(first.stdout)["trials"]] == [9, 10]
