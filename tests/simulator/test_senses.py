"""Each sense of docs/model.md §2 (and §7's) on a small hand-built swarm, through the controller's
namespace, computed by the kernels and by the reference."""

import numpy as np
import pytest

from simulator import kernels
from simulator.config import SimConfig
from simulator.inputs import build_inputs
from simulator.senses import KNOWN_SENSES, Senses
from tests.simulator.conftest import make_map, swarm

# Vehicle 0 at the origin; 1 at distance 5 (beyond r_isolated 4); 2 at distance 0.5 (within
# r_crowded 1); 3 far away (empty neighbourhood); 4 near 0 but dead.
POS = [[0, 0, 0], [5, 0, 0], [0, 0.5, 0], [30, 0, 0], [0, 0, 0.7]]
VEL = [[1, 0, 0], [0, 2, 0], [0, 0, 1], [1, 1, 0], [5, 5, 5]]
ALIVE = [True, True, True, True, False]
TARGET = (3.0, 4.0, 0.0)
DEFAULTS = SimConfig()


def sense(names, engine=kernels, pos=POS, vel=VEL, alive=ALIVE, config=DEFAULTS, world=None):
    world = world or make_map([TARGET])
    inputs = build_inputs(config, world)
    state = swarm(pos, vel, alive, world=world)
    if world.mission.region is not None:  # cells 0–2 seen (of 5, at x = 1, 3, …, 9)
        state.seen[0, :3] = True
    senses = Senses(tuple(names), len(pos))
    table = senses.table()
    engine.sense_step(state, inputs, False, senses.wants, table)
    return senses.namespace(state, table, [np.random.default_rng(0)])


EXPECTED = {
    # mean position of {1, 2} minus own, for vehicle 0; vehicle 1 sees only 0 and 2
    "getCenterNeighbors": {0: (2.5, 0.25, 0), 1: ((0 + 0) / 2 - 5, 0.25, 0), 3: (0, 0, 0)},
    "getAvgVelocity": {0: (0, 1, 0.5), 3: (0, 0, 0)},
    "getAvgHeading": {0: (0, 0.5, 0.5), 2: (0.5, 0.5, 0), 3: (0, 0, 0)},
    "myClosestNeighbor": {0: (0, 0.5, 0), 1: (-5, 0, 0), 3: (0, 0, 0)},  # 1: 0 at 5 < 2 at 5.02
    "getAwayVector": {0: (0, -0.5, 0), 2: (0, 0.5, 0), 1: (0, 0, 0)},
    "getCloserVector": {0: (5, 0, 0), 1: (-5, 0.25, 0), 3: (0, 0, 0)},
    "avoidVector": {0: (0, -0.5, 0), 1: (0, 0, 0)},  # d_min 1.5
    # d_comfort 3.0; equation 13 as printed: from the far ones toward the vehicle
    "centerVector": {0: (-5, 0, 0), 2: (-5, 0.5, 0)},
    "getTargetPosition": {0: (3, 4, 0), 1: (-2, 4, 0), 3: (-27, 4, 0)},
    "myCurVelocity": {1: (0, 2, 0)},
    "myCurPosition": {3: (30, 0, 0)},
    "unitVector": {0: (1, 1, 1)},
    "doubleVector": {2: (2, 2, 2)},
    # the ground's top is y = -3: 3 below everyone, within the sensor radius 8; the sense is
    # the ground box's position, its centre (0, -5, 0), less own
    "getClosestObstacle": {0: (0, -5, 0), 2: (0, -5.5, 0)},
}
# the other readings (center_sign "toward", obstacle_sense "surface"): the earlier model's
OTHER_READINGS = SimConfig(center_sign="toward", obstacle_sense="surface")
OTHER_EXPECTED = {
    "centerVector": {0: (5, 0, 0), 2: (5, -0.5, 0)},
    "getClosestObstacle": {0: (0, -3, 0), 2: (0, -3.5, 0)},  # the nearest point of the ground
}
CASES = [(name, row, value) for name, rows in EXPECTED.items() for row, value in rows.items()]


@pytest.mark.parametrize(("name", "row", "value"), CASES)
def test_sense_by_hand(name, row, value, engine):
    got = getattr(sense([name], engine), name)
    np.testing.assert_allclose(got[row], value, atol=1e-12)


@pytest.mark.parametrize(
    ("name", "row", "value"),
    [(name, row, value) for name, rows in OTHER_EXPECTED.items() for row, value in rows.items()],
)
def test_the_other_readings_by_hand(name, row, value, engine):
    got = getattr(sense([name], engine, config=OTHER_READINGS), name)
    np.testing.assert_allclose(got[row], value, atol=1e-12)


SOLID_MAP = make_map(
    [TARGET],
    boxes=[{"min": [4, -1, -1], "max": [6, 1, 3]}],  # centre (5, 0, 1)
    spheres=[{"center": [0, 0, -6], "radius": 1.5}],
)


@pytest.mark.parametrize(
    ("where", "position", "surface"),
    [
        ((2.5, 0, 0), (5, 0, 1), (4, 0, 0)),  # the box is nearest (1.5 away; the ground 3)
        ((0, 0, -3), (0, 0, -6), (0, 0, -4.5)),  # the sphere (1.5 away)
        ((0, -1, 0), (0, -5, 0), (0, -3, 0)),  # the ground (2 away)
    ],
)
def test_closest_obstacle_is_the_nearest_solid_s_position(engine, where, position, surface):
    for reading, point in (("position", position), ("surface", surface)):
        inputs = build_inputs(SimConfig(obstacle_sense=reading), SOLID_MAP)
        state = swarm([where])
        senses = Senses(("getClosestObstacle",), 1)
        table = senses.table()
        engine.sense_step(state, inputs, False, senses.wants, table)
        got = senses.namespace(state, table, [np.random.default_rng(0)]).getClosestObstacle
        np.testing.assert_allclose(got[0], np.subtract(point, where), atol=1e-12, err_msg=reading)


# a swarm of roles: vehicles 0–1 of role 0, 2–4 of role 1 (4 is dead); the nearest of the
# other role, less own: 0 sees 2 at 0.5, 1 sees 2 at 5.02, 2 sees 0; 3 (at 30) sees nobody
ROLES_EXPECTED = {
    "getClosestOtherRole": {0: (0, 0.5, 0), 1: (-5, 0.5, 0), 2: (0, -0.5, 0), 3: (0, 0, 0)},
}


@pytest.mark.parametrize(
    ("name", "row", "value"),
    [(name, row, value) for name, rows in ROLES_EXPECTED.items() for row, value in rows.items()],
)
def test_the_senses_of_a_swarm_of_roles_by_hand(name, row, value, engine):
    got = getattr(sense([name], engine, config=SimConfig(vehicles=5, roles=(2, 3))), name)
    np.testing.assert_allclose(got[row], value, atol=1e-12)


# a recon region of 5 cells of side 2 along x, centres (1, 0, 0) … (9, 0, 0), the first
# three seen: the nearest unseen is (7, 0, 0), or (9, 0, 0) from beyond it
RECON_MAP = make_map(
    [],
    mission={"kind": "recon", "region": {"min": [0, -1, -1], "max": [10, 1, 1]}, "cell": 2.0,
             "view_radius": 1.0},
)  # fmt: skip
RECON_EXPECTED = {
    "getNearestUnseen": {0: (7, 0, 0), 1: (2, 0, 0), 2: (7, -0.5, 0), 3: (-21, 0, 0)},
}


@pytest.mark.parametrize(
    ("name", "row", "value"),
    [(name, row, value) for name, rows in RECON_EXPECTED.items() for row, value in rows.items()],
)
def test_the_nearest_unseen_cell_by_hand(name, row, value, engine):
    got = getattr(sense([name], engine, world=RECON_MAP), name)
    np.testing.assert_allclose(got[row], value, atol=1e-12)


def test_every_known_sense_is_tested_by_hand():
    from tests.simulator.test_guard import EXPECTED as TEAMS_EXPECTED  # a guard mission's

    by_hand = set(EXPECTED) | set(ROLES_EXPECTED) | set(RECON_EXPECTED) | {"noise"}
    by_hand |= {"getClosestEnemy"} & set(TEAMS_EXPECTED)
    assert by_hand == set(KNOWN_SENSES)


def test_closest_obstacle_out_of_range_is_zero(engine):
    got = sense(
        ["getClosestObstacle"], engine, pos=[[0, 5.5, 0], [0, 4.9, 0]], vel=None, alive=None
    )
    # 8.5 and 7.9 above the ground's top: the first senses nothing, the second its centre
    np.testing.assert_allclose(got.getClosestObstacle, [[0, 0, 0], [0, -9.9, 0]], atol=1e-12)


def test_dead_vehicle_is_nobody_s_neighbour(engine):
    # vehicle 4 (dead) sits 0.7 from vehicle 0: nearer than vehicle 2 would be if 2 were gone
    got = sense(["myClosestNeighbor"], engine, alive=[True, True, False, True, False])
    np.testing.assert_allclose(got.myClosestNeighbor[0], (5, 0, 0))


def test_sensor_radius_bounds_the_neighbourhood(engine):
    got = sense(["getCenterNeighbors"], engine, config=SimConfig(sensor_radius=4.9))
    np.testing.assert_allclose(got.getCenterNeighbors[0], (0, 0.5, 0))


def test_noise_is_uniform_in_the_unit_cube_and_fresh():
    first = sense(["noise"]).noise
    assert first.shape == (5, 3) and np.all(np.abs(first) <= 1) and len(np.unique(first)) == 15


def test_constants_cannot_be_changed_by_a_controller():
    value = sense(["unitVector"]).unitVector
    with pytest.raises(ValueError):
        value[0, 0] = 5.0


_TO_SPHERE = np.array([0, 2.5, -3.0])  # from (0, −2.5, −3) to the sphere's centre (0, 0, −6)


@pytest.mark.parametrize(
    ("world", "where", "position", "surface"),
    [
        (make_map([TARGET]), (0, -1, 0), (0, 0, 0), (0, 0, 0)),  # no solid: nothing sensed
        # 0.5 above the ground's top, 2.4 from the sphere: the sphere
        (SOLID_MAP, (0, -2.5, -3), _TO_SPHERE, _TO_SPHERE * (1 - 1.5 / np.linalg.norm(_TO_SPHERE))),
        (SOLID_MAP, (2.5, 0, 0), (2.5, 0, 1), (1.5, 0, 0)),  # the box, as over a solid ground
    ],
)
def test_a_penetrable_ground_is_no_obstacle_to_sense(engine, world, where, position, surface):
    for reading, expected in (("position", position), ("surface", surface)):
        inputs = build_inputs(SimConfig(ground="penetrable", obstacle_sense=reading), world)
        state = swarm([where])
        senses = Senses(("getClosestObstacle",), 1)
        table = senses.table()
        engine.sense_step(state, inputs, False, senses.wants, table)
        got = senses.namespace(state, table, [np.random.default_rng(0)]).getClosestObstacle
        np.testing.assert_allclose(got[0], expected, atol=1e-12, err_msg=reading)
