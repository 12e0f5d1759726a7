"""The pybullet scene, and the compiled geometry of the hot path against pybullet's answers."""

import numpy as np
import pybullet as p
import pytest

from simulator.config import SimConfig
from simulator.inputs import build_inputs
from simulator.kernels.geometry import nearest_solid, swept_distance
from simulator.scene import PybulletScene, cone_vertices, heading_quaternion
from tests.simulator.conftest import make_map

WORLD = make_map(
    [(0, 20, 0)],
    boxes=[{"min": [2, -3, 2], "max": [4, 10, 5]}],
    spheres=[{"center": [0, 10, 0], "radius": 2.0}],
)
SOLIDS = build_inputs(SimConfig(), WORLD).solids
LO, HI = [-10, -10, -10], [10, 15, 10]


@pytest.fixture(scope="module")
def scene():
    world = PybulletScene(WORLD, SimConfig(), vehicles=2)
    yield world
    world.close()


def kernel_nearest(points):
    near, dist = np.empty_like(points), np.empty(len(points))
    nearest_solid(points, SOLIDS, near, dist, np.empty(len(points), np.int64))
    return near, dist


def test_closest_points_agree_with_pybullet(scene):
    points = np.random.default_rng(1).uniform(LO, HI, (200, 3))
    ours, our_dist = kernel_nearest(points)
    theirs, their_dist = scene.closest_points(points)
    np.testing.assert_allclose(our_dist, their_dist, atol=2e-3)  # pybullet's probe is a ball
    outside = our_dist > 0.01
    np.testing.assert_allclose(ours[outside], theirs[outside], atol=2e-3)


def test_swept_segments_agree_with_pybullet_rays(scene):
    rng = np.random.default_rng(2)
    p0, p1 = rng.uniform(LO, HI, (600, 3)), rng.uniform(LO, HI, (600, 3))
    # a ray that starts inside a solid reports nothing in bullet: keep both ends outside
    clear = (kernel_nearest(p0)[1] > 0.01) & (kernel_nearest(p1)[1] > 0.01)
    p0, p1 = p0[clear], p1[clear]
    ours = np.array(
        [swept_distance(a, b - a, SOLIDS)[0] <= 0.0 for a, b in zip(p0, p1, strict=True)]
    )
    assert 50 < ours.sum() < len(p0) - 50  # both answers well represented
    np.testing.assert_array_equal(ours, scene.ray_hits(p0, p1))


@pytest.mark.parametrize("direction", [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (1, 2, -3)])
def test_cone_tip_points_along_the_heading(direction):
    q = heading_quaternion(np.array(direction, float))
    tip = np.array(p.rotateVector(q, [1, 0, 0]))
    np.testing.assert_allclose(tip, np.array(direction) / np.linalg.norm(direction), atol=1e-6)


@pytest.mark.parametrize(("extent", "tip", "base"), [("midpoint", 0.4, -0.4), ("breve", 0.8, -0.4)])
def test_cone_meshes_span_the_configured_extent(extent, tip, base):
    verts = cone_vertices(SimConfig(cone_extent=extent))
    assert verts[0].tolist() == [tip, 0.0, 0.0]
    assert np.allclose(verts[1:, 0], base) and np.allclose(
        np.hypot(verts[1:, 1], verts[1:, 2]), 0.1
    )
