"""The compiled kernels compute what the numpy reference computes, step by step."""

import copy
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from simulator import fast_sense
from simulator.config import SimConfig
from simulator.controllers import Controller, load_controller
from simulator.fast_flight import FastFlight
from simulator.fitness import Tally
from simulator.maps import load_map
from simulator.neighbours import DenseNeighbours
from simulator.sensors import Senses
from simulator.swarm import SwarmState
from simulator.trial import Flight, _flight_class, run_trials
from tests.simulator.conftest import make_map

WORLD = make_map(
    [(0, 2, 0), (3, 0, 1), (-2, 1, 2)],
    boxes=[{"min": [1, -3, -1], "max": [2, 1, 1]}],
    spheres=[{"center": [-2, 0, -2], "radius": 1.0}],
)
CONFIG = SimConfig(target_radius=1.5)


def random_state(seed: int, k: int = 3, n: int = 15) -> SwarmState:
    """A crowded swarm next to the ground, a box and a sphere: contacts happen."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform([-3, -2.8, -3], [3, 2, 3], (k, n, 3))
    heading = rng.normal(size=(k, n, 3))
    speed = rng.uniform(1, 2, (k, n, 1))
    vel = heading / np.linalg.norm(heading, axis=2, keepdims=True) * speed
    alive = rng.random((k, n)) > 0.15
    reached = rng.integers(0, 4, (k, n))
    return SwarmState(pos, vel, alive, reached, 3)


def desired_velocities(seed: int, rows: int) -> np.ndarray:
    rng = np.random.default_rng(seed + 100)
    out = rng.normal(scale=5, size=(rows, 3))
    out[::7] = np.nan
    out[1::7] = 0.0
    out[2::7] = 1e308
    return out


@pytest.mark.parametrize("seed", range(6))
def test_kernel_senses_equal_numpy_senses(seed):
    state = random_state(seed)
    names = fast_sense.SENSE_ROWS
    nb = DenseNeighbours(state.pos, state.alive, CONFIG.sensor_radius)
    ours = Senses(names, WORLD, CONFIG, state.alive.size).namespace(state, nb, [])
    table = np.zeros((len(names), *state.pos.shape))
    radii = np.array([8.0, 1.0, 4.0, 1.5, 3.0])
    solids = (WORLD.box_min, WORLD.box_max, WORLD.sphere_center, WORLD.sphere_radius)
    wants = np.ones(len(names), bool)
    fast_sense.sense_all(
        state.pos, state.vel, state.alive, state.reached, WORLD.targets, radii, wants, solids,
        table,
    )  # fmt: skip
    for row, name in enumerate(names):
        np.testing.assert_allclose(table[row].reshape(-1, 3), getattr(ours, name), atol=1e-12)


def fly_one_step(flight_class, state, desired):
    state = copy.deepcopy(state)
    ctl = Controller("fixed", ("myCurVelocity",), SimpleNamespace(control=lambda s: desired))
    tally = Tally(state.alive.shape, WORLD, CONFIG, end=1.0)
    flight = flight_class(ctl, WORLD, CONFIG, state, [], tally)
    flight.static_dist[:] = np.random.default_rng(0).uniform(0, 0.6, state.alive.size)
    flight.advance(0.05)
    return state, tally, flight.static_dist


@pytest.mark.parametrize("seed", range(6))
def test_kernel_step_equals_numpy_step(seed):
    state = random_state(seed)
    desired = desired_velocities(seed, state.alive.size)
    ref, ref_tally, ref_dist = fly_one_step(Flight, state, desired)
    got, got_tally, got_dist = fly_one_step(FastFlight, state, desired)
    assert (ref.alive != state.alive).any()  # the case has crashes
    assert (ref.reached != state.reached).any()  # and targets reached
    np.testing.assert_array_equal(got.alive, ref.alive)
    np.testing.assert_array_equal(got.reached, ref.reached)
    np.testing.assert_allclose(got.pos, ref.pos, atol=1e-12)
    np.testing.assert_allclose(got.vel, ref.vel, atol=1e-12)
    np.testing.assert_allclose(got_dist, ref_dist, atol=1e-12)
    np.testing.assert_array_equal(got_tally.crash_time, ref_tally.crash_time)
    np.testing.assert_allclose(got_tally.center, ref_tally.center, atol=1e-12)
    np.testing.assert_allclose(got_tally.target, ref_tally.target, atol=1e-12)


def test_whole_trials_agree_between_engines():
    ctl, world = load_controller("handcoded"), load_map("baseline")
    numpy_runs = run_trials(ctl, world, SimConfig(time=20.0, engine="numpy"), 3, 2)
    kernel_runs = run_trials(ctl, world, SimConfig(time=20.0), 3, 2)
    for a, b in zip(numpy_runs, kernel_runs, strict=True):
        assert (a.targets_reached, a.crashes) == (b.targets_reached, b.crashes)
        assert a.fitness == pytest.approx(b.fitness, rel=1e-9)


def test_engine_choice(monkeypatch):
    small = random_state(0)
    assert _flight_class(SimConfig(), small) is FastFlight
    assert _flight_class(SimConfig(engine="numpy"), small) is Flight
    assert _flight_class(SimConfig(neighbour_search="kdtree"), small) is Flight
    monkeypatch.setitem(sys.modules, "simulator.fast_flight", None)  # as if numba were missing
    assert _flight_class(SimConfig(), small) is Flight


@pytest.mark.parametrize("name", fast_sense.SENSE_ROWS)
def test_a_sense_asked_alone_is_the_same(name):
    state = random_state(11)
    nb = DenseNeighbours(state.pos, state.alive, CONFIG.sensor_radius)
    ours = Senses((name,), WORLD, CONFIG, state.alive.size).namespace(state, nb, [])
    table = np.zeros((len(fast_sense.SENSE_ROWS), *state.pos.shape))
    wants = np.array([row == name for row in fast_sense.SENSE_ROWS])
    solids = (WORLD.box_min, WORLD.box_max, WORLD.sphere_center, WORLD.sphere_radius)
    radii = np.array([8.0, 1.0, 4.0, 1.5, 3.0])
    fast_sense.sense_all(
        state.pos, state.vel, state.alive, state.reached, WORLD.targets, radii, wants, solids,
        table,
    )  # fmt: skip
    row = fast_sense.SENSE_ROWS.index(name)
    np.testing.assert_allclose(table[row].reshape(-1, 3), getattr(ours, name), atol=1e-12)
