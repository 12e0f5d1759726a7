"""Each sensor of SPEC §2 on small hand-built swarms, by both neighbour searches."""

import numpy as np
import pytest

from simulator.config import SimConfig
from simulator.neighbours import neighbours
from simulator.sensors import KNOWN_SENSES, Senses
from tests.simulator.conftest import make_map, swarm

# Vehicle 0 at the origin; 1 at distance 5 (beyond r_isolated 4); 2 at distance 0.5 (within
# r_crowded 1); 3 far away (empty neighbourhood); 4 near 0 but dead.
POS = [[0, 0, 0], [5, 0, 0], [0, 0.5, 0], [30, 0, 0], [0, 0, 0.7]]
VEL = [[1, 0, 0], [0, 2, 0], [0, 0, 1], [1, 1, 0], [5, 5, 5]]
ALIVE = [True, True, True, True, False]
TARGET = (3.0, 4.0, 0.0)
DEFAULTS = SimConfig()


def sense(names, dense: bool, pos=POS, vel=VEL, alive=ALIVE, config=DEFAULTS):
    world = make_map([TARGET])
    state = swarm(pos, vel, alive)
    nb = neighbours(state.pos, state.alive, config.sensor_radius, dense)
    senses = Senses(tuple(names), world, config, len(pos))
    return senses.namespace(state, nb, [np.random.default_rng(0)])


EXPECTED = {
    # mean position of {1, 2} minus own, for vehicle 0; vehicle 1 sees only 0 and 2
    "getCenterNeighbors": {0: (2.5, 0.25, 0), 1: ((0 + 0) / 2 - 5, 0.25, 0), 3: (0, 0, 0)},
    "getAvgVelocity": {0: (0, 1, 0.5), 3: (0, 0, 0)},
    "getAvgHeading": {0: (0, 0.5, 0.5), 2: (0.5, 0.5, 0), 3: (0, 0, 0)},
    "myClosestNeighbor": {0: (0, 0.5, 0), 1: (-5, 0, 0), 3: (0, 0, 0)},  # 1: 0 at 5 < 2 at 5.02
    "getAwayVector": {0: (0, -0.5, 0), 2: (0, 0.5, 0), 1: (0, 0, 0)},
    "getCloserVector": {0: (5, 0, 0), 1: (-5, 0.25, 0), 3: (0, 0, 0)},
    "avoidVector": {0: (0, -0.5, 0), 1: (0, 0, 0)},  # d_min 1.5
    "centerVector": {0: (5, 0, 0), 2: (5, -0.5, 0)},  # d_comfort 3.0
    "getTargetPosition": {0: (3, 4, 0), 1: (-2, 4, 0), 3: (-27, 4, 0)},
    "myCurVelocity": {1: (0, 2, 0)},
    "myCurPosition": {3: (30, 0, 0)},
    "unitVector": {0: (1, 1, 1)},
    "doubleVector": {2: (2, 2, 2)},
    # the ground's top is y = -3: 3 below everyone, within the sensor radius 8
    "getClosestObstacle": {0: (0, -3, 0), 2: (0, -3.5, 0)},
}
CASES = [(name, row, value) for name, rows in EXPECTED.items() for row, value in rows.items()]


@pytest.mark.parametrize("dense", [True, False], ids=["dense", "kdtree"])
@pytest.mark.parametrize(("name", "row", "value"), CASES)
def test_sensor_by_hand(name, row, value, dense):
    got = getattr(sense([name], dense), name)
    np.testing.assert_allclose(got[row], value, atol=1e-12)


def test_closest_obstacle_out_of_range_is_zero():
    got = sense(["getClosestObstacle"], True, pos=[[0, 5.5, 0], [0, 4.9, 0]], vel=None, alive=None)
    np.testing.assert_array_equal(got.getClosestObstacle, [[0, 0, 0], [0, -7.9, 0]])


def test_dead_vehicle_is_nobody_s_neighbour():
    # vehicle 4 (dead) sits 0.7 from vehicle 0: nearer than vehicle 2 would be if 2 were gone
    got = sense(["myClosestNeighbor"], True, alive=[True, True, False, True, False])
    np.testing.assert_allclose(got.myClosestNeighbor[0], (5, 0, 0))


def test_sensor_radius_bounds_the_neighbourhood():
    got = sense(["getCenterNeighbors"], True, config=SimConfig(sensor_radius=4.9))
    np.testing.assert_allclose(got.getCenterNeighbors[0], (0, 0.5, 0))


def test_noise_is_uniform_in_the_unit_cube_and_fresh():
    names = ["noise"]
    first = sense(names, True).noise
    assert first.shape == (5, 3) and np.all(np.abs(first) <= 1) and len(np.unique(first)) == 15


def test_constants_cannot_be_changed_by_a_controller():
    value = sense(["unitVector"], True).unitVector
    with pytest.raises(ValueError):
        value[0, 0] = 5.0


def test_dense_and_kdtree_agree_on_a_random_swarm():
    rng = np.random.default_rng(7)
    pos, vel = rng.uniform(-10, 10, (150, 3)), rng.normal(size=(150, 3))
    alive = rng.random(150) > 0.1
    names = [n for n in KNOWN_SENSES if n != "noise"]
    dense, tree = sense(names, True, pos, vel, alive), sense(names, False, pos, vel, alive)
    for name in names:
        np.testing.assert_allclose(
            getattr(tree, name), getattr(dense, name), atol=1e-12, err_msg=name
        )
