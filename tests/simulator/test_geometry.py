"""The analytic distances of the hot path against brute force, and numpy against numba."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from simulator.fast_geometry import nearest_solid, swept_distance
from simulator.geometry import closest_static, segment_box_distance, swept_static_distance
from tests.simulator.conftest import make_map

coord = st.floats(-10, 10, allow_nan=False)
point = st.tuples(coord, coord, coord)


def sampled_distance(p0, p1, lo, hi, samples=2001):
    """Distance to the box at many points of the segment: an upper bound of the least."""
    t = np.linspace(0, 1, samples)[:, None]
    points = p0 + t * (p1 - p0)
    return np.linalg.norm(points - np.clip(points, lo, hi), axis=1).min()


@settings(max_examples=300, deadline=None)
@given(point, point, point, st.tuples(*[st.floats(0.1, 5)] * 3))
def test_segment_box_distance_is_the_least_along_the_segment(p0, p1, corner, size):
    p0, p1, lo = np.array(p0), np.array(p1), np.array(corner)
    hi = lo + np.array(size)
    exact = segment_box_distance(p0[None], (p1 - p0)[None], lo, hi)[0]
    sampled = sampled_distance(p0, p1, lo, hi)
    step = np.linalg.norm(p1 - p0) / 2000  # distance is 1-Lipschitz along the segment
    assert sampled - step - 1e-9 <= exact <= sampled + 1e-9


WORLD = make_map(
    [(0, 10, 0)],
    boxes=[{"min": [1, -3, -1], "max": [2, 1, 1]}],
    spheres=[{"center": [-2, 0, -2], "radius": 1.0}],
)
SOLIDS = (WORLD.box_min, WORLD.box_max, WORLD.sphere_center, WORLD.sphere_radius)


def test_compiled_geometry_equals_numpy():
    rng = np.random.default_rng(3)
    p0 = rng.uniform([-5, -8, -5], [5, 4, 5], (500, 3))
    p1 = p0 + rng.normal(scale=2, size=(500, 3))
    ours = np.array([swept_distance(a, b - a, *SOLIDS) for a, b in zip(p0, p1, strict=True)])
    np.testing.assert_allclose(ours, swept_static_distance(p0, p1, WORLD), atol=1e-12)
    near, dist = np.empty_like(p0), np.empty(len(p0))
    nearest_solid(p0, *SOLIDS, near, dist)
    ref_near, ref_dist = closest_static(p0, WORLD)
    np.testing.assert_allclose(dist, ref_dist, atol=1e-12)
    np.testing.assert_allclose(near, ref_near, atol=1e-12)
