"""Contact rules of docs/model.md §6 by hand, one step at a time, on both engines: real cones
(not their spheres), one crash per touching pair, solids first, no pass-through, causes."""

import pytest

from simulator.config import SimConfig
from simulator.fitness import new_tally
from simulator.inputs import CAUSES, build_inputs
from tests.simulator.conftest import make_map, swarm

OPEN = make_map([(0, 50, 0)], start=(0, 20, 0))
PLATE = make_map([(0, 50, 0)], start=(0, 20, 0), boxes=[{"min": [5, 0, -5], "max": [5.01, 40, 5]}])


def step_once(engine, pos, vel, world=OPEN, **config):
    """One control step flying on at the current velocities: (alive, cause names, times)."""
    cfg = SimConfig(**{"max_speed": 100.0, **config})
    inputs = build_inputs(cfg, world)
    state = swarm(pos, vel)
    pairs = engine.find_pairs(state.pos, state.alive, inputs.pair_radius, False)
    static = engine.static_distances(state.pos.reshape(-1, 3), inputs.solids)
    tally = new_tally(state.alive.shape)
    desired = state.vel.reshape(-1, 3).copy()
    engine.fly_step(state, desired, inputs, *pairs, cfg.dt, static, tally)
    causes = [CAUSES[c - 1] if c else None for c in tally.crash_cause[0]]
    return state.alive[0].tolist(), causes, tally.crash_time[0]


X = (1.0, 0, 0)


@pytest.mark.parametrize(
    ("pos", "vel", "alive", "why"),
    [
        ([[0, 20, 0], [0, 20.25, 0]], [X, X], [True, True], "parallel 0.25 apart: spheres touch"),
        ([[0, 20, 0], [0, 20.15, 0]], [X, X], [False, True], "parallel 0.15 apart: bases overlap"),
        ([[0, 20, 0], [0.85, 20, 0]], [X, (-1.0, 0, 0)], [False, True], "head on, tips meet"),
        ([[0, 20, 0], [0.95, 20, 0]], [X, (-1.0, 0, 0)], [True, True], "head on, 0.05 short"),
        ([[0, 20, 0], [0.3, 20.5, 0]], [X, (0, 1.0, 0)], [True, True], "crossing, apart"),
        ([[0.9, 20, 0], [0, 20, 0], [0, 20.15, 0]], [X, X, X], [True, False, True], "1 and 2"),
    ],
)
def test_vehicle_pairs(engine, pos, vel, alive, why):
    got, causes, _ = step_once(engine, pos, vel)
    assert got == alive, why
    assert all(c == "vehicle" for c, a in zip(causes, alive, strict=True) if not a)


def test_a_pair_crashes_both_when_asked(engine):
    got, _, _ = step_once(engine, [[0, 20, 0], [0, 20.15, 0]], [X, X], pair_crash="both")
    assert got == [False, False]


def test_a_pass_between_two_tests_is_seen_only_with_substeps(engine):
    """Two cones swapping places within one step touch nothing at its end; Breve's
    integration steps (10 per control step) see them meet."""
    pos, vel = [[-0.6, 20, 0], [0.6, 20, 0]], [(24.0, 0, 0), (-24.0, 0, 0)]
    assert step_once(engine, pos, vel)[0] == [True, True]
    alive, causes, times = step_once(engine, pos, vel, contact_substeps=10)
    assert alive == [False, True] and causes[0] == "vehicle"
    assert times[0] == pytest.approx(0.01)  # 1.2 apart, closing at 48: tips meet at 0.0083


DOWN, FLAT = (0, -1.0, 0), (1.0, 0, 0)


@pytest.mark.parametrize(
    ("y", "vel", "extent", "crashed", "why"),
    [
        (-2.57, DOWN, "midpoint", True, "diving: tip at −3.02 after the step, in the ground"),
        (-2.50, DOWN, "midpoint", False, "diving: tip at −2.95"),
        (-2.92, FLAT, "midpoint", True, "level: the base's rim 0.1 below, at −3.02"),
        (-2.85, FLAT, "midpoint", False, "level: the rim 0.05 above the ground"),
        (-2.17, DOWN, "breve", True, "Breve's cone: tip h ahead of −2.22, at −3.02"),
        (-2.17, DOWN, "midpoint", False, "the same, tip h/2 ahead at −2.62"),
    ],
)
def test_ground_contact_is_the_cone_s(engine, y, vel, extent, crashed, why):
    alive, causes, _ = step_once(engine, [[0, y, 0]], [vel], cone_extent=extent)
    assert alive == [not crashed], why
    assert causes == (["ground"] if crashed else [None])


def test_nothing_passes_through_the_ground_unseen(engine):
    # 6 units down in one step: starts 2 above the ground's top, ends below its bottom
    alive, causes, _ = step_once(engine, [[0, -1, 0]], [(0, -120.0, 0)], max_speed=120.0)
    assert alive == [False] and causes == ["ground"]


def test_nothing_passes_through_a_thin_obstacle_unseen(engine):
    # a plate 0.01 thick at x = 5: from x = 4.5 to x = 5.5 in one step, clear at both ends
    alive, causes, _ = step_once(engine, [[4.5, 20, 0]], [(20.0, 0, 0)], world=PLATE)
    assert alive == [False] and causes == ["obstacle"]


def test_a_solid_is_tested_before_the_vehicles(engine):
    # vehicle 0 touches the ground and vehicle 1; the ground takes it, 1 flies on
    pos, vel = [[0, -2.92, 0], [0, -2.77, 0]], [FLAT, FLAT]
    alive, causes, _ = step_once(engine, pos, vel)
    assert alive == [False, True] and causes == ["ground", None]


@pytest.mark.parametrize(
    ("y", "vel", "why"),
    [
        (-2.57, DOWN, "tip in the ground after the step"),
        (-5.0, FLAT, "level inside the ground"),
        (-1.0, (0, -200.0, 0), "straight through the ground within one step"),
    ],
)
def test_a_penetrable_ground_is_flown_through(engine, y, vel, why):
    assert step_once(engine, [[0, y, 0]], [vel])[0] == [False], why  # the solid ground
    alive, causes, _ = step_once(engine, [[0, y, 0]], [vel], ground="penetrable")
    assert (alive, causes) == ([True], [None]), why


def test_an_obstacle_is_still_an_obstacle_over_a_penetrable_ground(engine):
    """The plate becomes the first box of the solids, and a crash on it is still an obstacle's."""
    alive, causes, _ = step_once(engine, [[4.8, 20, 0]], [X], world=PLATE, ground="penetrable")
    assert (alive, causes) == ([False], ["obstacle"])
