"""The numpy geometry of the hot path agrees with pybullet's answers on random points."""

import numpy as np
import pytest

from simulator.config import SimConfig
from simulator.geometry import closest_static, swept_static_distance
from simulator.world import PybulletWorld, heading_quaternion
from tests.simulator.conftest import make_map

WORLD = make_map(
    [(0, 20, 0)],
    boxes=[{"min": [2, -3, 2], "max": [4, 10, 5]}],
    spheres=[{"center": [0, 10, 0], "radius": 2.0}],
)
LO, HI = [-10, -10, -10], [10, 15, 10]


@pytest.fixture(scope="module")
def scene():
    world = PybulletWorld(WORLD, SimConfig(), vehicles=2)
    yield world
    world.close()


def test_closest_points_agree_with_pybullet(scene):
    points = np.random.default_rng(1).uniform(LO, HI, (200, 3))
    ours, our_dist = closest_static(points, WORLD)
    theirs, their_dist = scene.closest_points(points)
    np.testing.assert_allclose(our_dist, their_dist, atol=2e-3)  # pybullet's probe is a ball
    outside = our_dist > 0.01
    np.testing.assert_allclose(ours[outside], theirs[outside], atol=2e-3)


def test_swept_segments_agree_with_pybullet_rays(scene):
    rng = np.random.default_rng(2)
    p0, p1 = rng.uniform(LO, HI, (600, 3)), rng.uniform(LO, HI, (600, 3))
    # a ray that starts inside a solid reports nothing in bullet: keep both ends outside
    clear = (closest_static(p0, WORLD)[1] > 0.01) & (closest_static(p1, WORLD)[1] > 0.01)
    p0, p1 = p0[clear], p1[clear]
    ours = swept_static_distance(p0, p1, WORLD) <= 0.0
    assert 50 < ours.sum() < len(p0) - 50  # both answers well represented
    np.testing.assert_array_equal(ours, scene.ray_hits(p0, p1))


@pytest.mark.parametrize("direction", [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (1, 2, -3)])
def test_cone_tip_points_along_the_heading(direction):
    import pybullet as p

    q = heading_quaternion(np.array(direction, float))
    tip = np.array(p.rotateVector(q, [1, 0, 0]))
    np.testing.assert_allclose(tip, np.array(direction) / np.linalg.norm(direction), atol=1e-6)
