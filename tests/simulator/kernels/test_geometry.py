"""Distances to the solids: the reference against brute force, the kernels against it."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from simulator import kernels
from simulator.config import SimConfig
from simulator.inputs import build_inputs
from simulator.kernels.geometry import nearest_solid, swept_distance
from simulator.reference.geometry import closest_static, segment_box_distance, swept_solid
from tests.simulator.conftest import OBSTACLE_WORLD

coord = st.floats(-10, 10, allow_nan=False)
point = st.tuples(coord, coord, coord)
SOLIDS = build_inputs(SimConfig(), OBSTACLE_WORLD).solids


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


def far_apart(points):
    """The points whose nearest solid is nearer than the next by more than rounding."""
    gaps = np.sort(np.stack([static_distance_to(points, s) for s in range(3)], axis=1), axis=1)
    return gaps[:, 1] - gaps[:, 0] > 1e-9


def static_distance_to(points, solid):
    if solid < len(SOLIDS.box_min):
        lo, hi = SOLIDS.box_min[solid], SOLIDS.box_max[solid]
        return np.linalg.norm(points - np.clip(points, lo, hi), axis=1)
    centre = SOLIDS.sphere_center[solid - len(SOLIDS.box_min)]
    return np.maximum(np.linalg.norm(points - centre, axis=1) - SOLIDS.sphere_radius[0], 0)


def test_compiled_geometry_equals_the_reference():
    rng = np.random.default_rng(3)
    p0 = rng.uniform([-5, -8, -5], [5, 4, 5], (500, 3))
    p1 = p0 + rng.normal(scale=2, size=(500, 3))
    ours = [swept_distance(tuple(a), tuple(b - a), SOLIDS) for a, b in zip(p0, p1, strict=True)]
    ref_gap, ref_which = swept_solid(p0, p1, SOLIDS)
    np.testing.assert_allclose([g for g, _ in ours], ref_gap, atol=1e-12)
    far = ref_gap > 1e-9  # where two solids are both touched, either may be named
    np.testing.assert_array_equal(np.array([w for _, w in ours])[far], ref_which[far])
    near, dist, which = np.empty_like(p0), np.empty(len(p0)), np.empty(len(p0), np.int64)
    nearest_solid(p0, SOLIDS, near, dist, which)
    ref_near, ref_dist, ref_which = closest_static(p0, SOLIDS)
    np.testing.assert_allclose(dist, ref_dist, atol=1e-12)
    np.testing.assert_allclose(near, ref_near, atol=1e-12)
    assert len(set(which)) == 3  # the ground, the box and the sphere are each the nearest
    np.testing.assert_array_equal(which[far_apart(p0)], ref_which[far_apart(p0)])
    np.testing.assert_allclose(kernels.static_distances(p0, SOLIDS), ref_dist, atol=1e-12)
