"""Whole trials: the compiled engine flies what the numpy reference flies."""

import numpy as np
import pytest

from simulator import kernels, reference
from simulator.config import SimConfig
from simulator.fitness import new_tally, results
from simulator.inputs import build_inputs, with_noise_keys
from simulator.loading import load_controller
from simulator.maps import load_map
from simulator.swarm import start_state
from simulator.trial import Flight, run_trials
from tests.simulator.conftest import controller_path


def fly(engine, controller, world, config, seed, trials):
    rngs = [np.random.default_rng(seed + k) for k in range(trials)]
    inputs = build_inputs(config, world)
    state = start_state(rngs, inputs, config)
    inputs = with_noise_keys(inputs, rngs)
    tally = new_tally(state.alive.shape)
    flight = Flight(controller, inputs, state, rngs, tally, engine=engine)
    for step in range(round(config.time / config.dt)):
        flight.advance((step + 1) * config.dt)
    return results(tally, state, [seed + k for k in range(trials)], world, config, config.time)


@pytest.mark.parametrize(
    ("controller", "config"),
    [
        ("handcoded", SimConfig(time=12.0, max_speed=1.0)),
        ("handcoded-unit", SimConfig(time=20.0, max_speed=1.0, contact_substeps=2)),
        (controller_path("appendix_d"), SimConfig(time=10.0)),
        ("handcoded-unit", SimConfig(time=12.0, max_speed=1.0, actuator_noise=0.1)),
    ],
)
def test_whole_trials_agree_between_engines(controller, config):
    ctl, world = load_controller(controller), load_map("baseline")
    ours = fly(kernels, ctl, world, config, 3, 2)
    theirs = fly(reference, ctl, world, config, 3, 2)
    assert sum(r.crashes for r in ours) > 0  # the flights test contact
    for a, b in zip(ours, theirs, strict=True):
        assert (a.targets_reached, a.crashes, a.crashes_vehicle) == (
            b.targets_reached,
            b.crashes,
            b.crashes_vehicle,
        )
        # the engines add sums in different orders: last bits differ, the flights do not
        assert a.fitness == pytest.approx(b.fitness, rel=1e-6)


def test_run_trials_is_the_kernels_flight():
    ctl, world = load_controller("handcoded"), load_map("baseline")
    config = SimConfig(time=12.0, max_speed=1.0)
    assert run_trials(ctl, world, config, 3, 2) == fly(kernels, ctl, world, config, 3, 2)
