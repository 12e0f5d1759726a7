"""Sensor and actuator noise: off by default, drawn from each trial's own stream, the same
whichever path flies it, and of the size asked for."""

import numpy as np
import pytest

from converter import convert_text
from simulator import SimConfig, SimulationError, load_controller, load_map, run_trials
from simulator.inputs import build_inputs, with_noise_keys
from simulator.kernels.noise import normal, perturb
from tests.simulator.test_program import APPENDIX_D

NOISY = SimConfig(time=15.0, sensor_noise=0.3, actuator_noise=0.2)


@pytest.fixture(scope="module")
def appendix_d(tmp_path_factory):
    path = tmp_path_factory.mktemp("noise") / "appendix_d.py"
    path.write_text(convert_text(APPENDIX_D.read_text()))
    return load_controller(path)


def test_the_stream_is_a_standard_normal_fixed_by_its_arguments():
    draws = np.array(
        [normal(7, s, v, 2, c) for s in range(100) for v in range(20) for c in range(3)]
    )
    assert abs(draws.mean()) < 0.05 and abs(draws.std() - 1) < 0.05
    assert normal(7, 3, 4, 2, 1) == normal(7, 3, 4, 2, 1) != normal(8, 3, 4, 2, 1)


@pytest.mark.parametrize(("relative", "expected"), [(False, 0.5), (True, 0.5 * 10.0)])
def test_perturb_scales_absolute_or_relative(relative, expected):
    rows = np.tile([[0.0, 6.0, 8.0]], (4000, 1))  # length 10
    perturb(rows, np.array([11, 12]), 2000, 5, 3, 0.5, relative)
    assert np.std(rows - [[0.0, 6.0, 8.0]]) == pytest.approx(expected, rel=0.05)


def test_noise_changes_the_flight_and_a_noiseless_one_draws_nothing(appendix_d):
    world = load_map("baseline")
    quiet = run_trials(appendix_d, world, SimConfig(time=15.0), 4, 2)
    noisy = run_trials(appendix_d, world, NOISY, 4, 2)
    assert [r.fitness for r in quiet] != [r.fitness for r in noisy]
    rng = np.random.default_rng(4)
    before = rng.bit_generator.state
    with_noise_keys(build_inputs(SimConfig(time=15.0), world), [rng])
    assert rng.bit_generator.state == before  # noiseless: the trial's own draws untouched
    with_noise_keys(build_inputs(NOISY, world), [rng])
    assert rng.bit_generator.state != before


@pytest.mark.parametrize("controller", ["appendix_d", "handcoded-unit"])
def test_a_noisy_trial_in_a_batch_equals_it_alone(controller, appendix_d):
    ctl = appendix_d if controller == "appendix_d" else load_controller(controller)
    world = load_map("map2")
    batch = run_trials(ctl, world, NOISY, 20, 3)
    assert batch == [run_trials(ctl, world, NOISY, 20 + k, 1)[0] for k in range(3)]


def test_compiled_and_step_by_step_flights_draw_the_same_noise(appendix_d):
    world = load_map("baseline")
    for config in (NOISY, NOISY.replace(noise_scale="relative")):
        compiled = run_trials(appendix_d, world, config, 9, 2)
        stepwise = run_trials(appendix_d, world, config, 9, 2, watcher=lambda step, state: None)
        assert compiled == stepwise


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"sensor_noise": -0.1}, "sensor_noise: expected a number ≥ 0"),
        ({"actuator_noise": float("inf")}, "actuator_noise"),
        ({"noise_scale": "loud"}, "noise_scale: expected one of 'absolute', 'relative'"),
    ],
)
def test_bad_noise_settings_are_refused(changes, message):
    with pytest.raises(SimulationError, match=message):
        SimConfig(**changes)
