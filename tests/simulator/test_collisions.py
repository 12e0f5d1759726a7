"""Continuous crashes (SPEC §5 step 5): head-on pairs, dives, and passes between two steps."""

import math

import numpy as np
import pytest

from simulator.collisions import static_hits, vehicle_hits_dense, vehicle_hits_tree
from simulator.config import SimConfig
from simulator.geometry import closest_static
from simulator.neighbours import DenseNeighbours
from tests.simulator.conftest import make_map

RHO = math.hypot(0.4, 0.1)  # the cone's circumscribed sphere about its axis midpoint
DT = 0.05


def pair_crashes(pos, vel, dense: bool):
    pos, vel = np.array([pos], float), np.array([vel], float)
    alive = np.ones(pos.shape[:2], bool)
    speed = np.linalg.norm(vel, axis=2).max()
    reach = 2 * RHO + 2 * speed * DT
    if dense:
        nb = DenseNeighbours(pos, alive, 8.0)
        return vehicle_hits_dense(nb, vel, DT, 2 * RHO, reach)[0]
    return vehicle_hits_tree(pos, alive, vel, DT, 2 * RHO, reach)[0]


@pytest.mark.parametrize("dense", [True, False], ids=["dense", "kdtree"])
@pytest.mark.parametrize(
    ("pos", "vel", "expected", "why"),
    [
        # 0.9 apart, closing at 2: 0.8 apart at the step's end, within 2ρ = 0.8246
        ([[-0.45, 0, 0], [0.45, 0, 0]], [[1, 0, 0], [-1, 0, 0]], [True, True], "head-on"),
        ([[-0.45, 0, 0], [0.45, 0, 0]], [[-1, 0, 0], [1, 0, 0]], [False, False], "parting"),
        # swap places in one step: 1.2 apart before and after, through each other between
        ([[-0.6, 0, 0], [0.6, 0, 0]], [[24, 0, 0], [-24, 0, 0]], [True, True], "fast pass"),
        # the same pass 1 apart sideways: never nearer than 1 > 2ρ
        ([[-0.6, 0, 0], [0.6, 1, 0]], [[24, 0, 0], [-24, 0, 0]], [False, False], "wide pass"),
        ([[0, 0, 0], [0.9, 0, 0], [5, 0, 0]], [[1, 0, 0]] * 3, [False] * 3, "formation"),
    ],
)
def test_vehicle_pairs(pos, vel, expected, why, dense):
    assert pair_crashes(pos, vel, dense).tolist() == expected, why


def static_crash(p0, p1, world=None):
    world = world or make_map([(0, 10, 0)])
    p0, p1 = np.array([p0], float), np.array([p1], float)
    d0 = closest_static(p0, world)[1]
    return bool(static_hits(p0, p1, d0, np.array([True]), world, RHO)[0][0])


@pytest.mark.parametrize(
    ("p0", "p1", "expected", "why"),
    [
        ((0, -2.5, 0), (0, -2.6, 0), True, "dive: 0.4 above the ground top y = −3 < ρ"),
        ((0, -2.5, 0), (0, -2.55, 0), False, "0.45 above: not yet"),
        ((0, 0, 0), (0, -10, 0), True, "straight through the ground box: both ends clear"),
        ((-5, -2.5, 0), (5, -2.5, 0), False, "skimming 0.5 above"),
        ((99.9, -5, 0), (100.5, -5, 0), True, "leaving through the ground's side"),
    ],
)
def test_ground(p0, p1, expected, why):
    assert static_crash(p0, p1) == expected, why


OBSTACLES = {
    "boxes": [{"min": [10, -3, -1], "max": [11, 5, 1]}],
    "spheres": [{"center": [0, 10, 0], "radius": 2.0}],
}


@pytest.mark.parametrize(
    ("p0", "p1", "expected"),
    [
        ((9, 0, 0), (12, 0, 0), True),  # through the 1-thick box; both ends 1 away
        ((9, 0, 1.5), (12, 0, 1.5), False),  # beside it, 0.5 > ρ
        ((0, 12.3, -3), (0, 12.3, 3), True),  # passes 0.3 above the sphere's top < ρ
        ((-3, 10, 0), (3, 10, 0), True),  # through the sphere
        ((-3, 12.5, 0), (3, 12.5, 0), False),  # 0.5 above its top
    ],
)
def test_map_obstacles(p0, p1, expected):
    world = make_map([(0, 20, 0)], **OBSTACLES)
    assert static_crash(p0, p1, world) == expected


def test_simulated_dive_crashes_every_vehicle_at_the_ground():
    from simulator.controllers import load_controller
    from simulator.trial import run_trials
    from tests.simulator.conftest import controller_path

    world = make_map([(0, 10, 0)], time=20.0)
    result = run_trials(load_controller(controller_path("dive")), world, SimConfig(), 0, 1)[0]
    assert result.crashes == 20
    # CP = β·L·Σ (T − t)/0.05 with L = 10; every t ≤ 6.5: turning from straight up to
    # down at a_max 2 takes ≤ 1.5, then ≤ 6.5 units of fall at speed 2 take ≤ 3.3
    assert result.crash_penalty >= 0.1 * 10.0 * 20 * (20.0 - 6.5) / 0.05


@pytest.mark.parametrize("engine", ["auto", "numpy"])
def test_a_dive_too_fast_for_point_tests_still_crashes_on_the_ground(engine):
    """At speed 120 a step is 6 units: more than the ground box's 4 and 2ρ together, so a
    vehicle can start a step above the ground and end it below, touching nothing at
    either end. Every vehicle must crash all the same, and on the ground's top side."""
    from simulator.controllers import load_controller
    from simulator.render import Recorder
    from simulator.trial import run_trials
    from tests.simulator.conftest import controller_path

    world = make_map([(0, 10, 0)], start=(0, 20, 0), time=5.0)
    fast = SimConfig(min_speed=120.0, max_speed=120.0, max_accel=1e5, max_turn=3.0)
    fast = fast.replace(engine=engine, vehicles=20)
    recorder = Recorder()
    ctl = load_controller(controller_path("plunge"))
    (result,) = run_trials(ctl, world, fast, 0, 1, recorder)
    assert result.crashes == 20
    final = recorder.trace()["position"][-1, 0]
    assert (final[:, 1] > -3.0).all()  # last seen above the ground, none fell through
