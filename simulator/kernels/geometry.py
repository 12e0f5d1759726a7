"""Compiled distances from points and segments to the map's solids (boxes, then spheres).

Solid s < B is box s (box 0 is the ground), solid B + t is sphere t. The kernels index
scalars and loop inside one call: numba passes every array argument as a reference-counted
struct, so a helper called per vehicle with arrays would cost more than its arithmetic.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def solid_count(solids):
    return solids.box_min.shape[0] + solids.sphere_radius.shape[0]


@njit(cache=True)
def point_to_solid(x, y, z, solids, s):
    """Nearest point of solid s to (x, y, z) and its distance, as (qx, qy, qz, d)."""
    boxes = solids.box_min.shape[0]
    if s < boxes:
        lo, hi = solids.box_min[s], solids.box_max[s]
        qx, qy, qz = min(max(x, lo[0]), hi[0]), min(max(y, lo[1]), hi[1]), min(max(z, lo[2]), hi[2])
    else:
        c, r = solids.sphere_center[s - boxes], solids.sphere_radius[s - boxes]
        ox, oy, oz = x - c[0], y - c[1], z - c[2]
        size = math.sqrt(ox * ox + oy * oy + oz * oz)
        if size <= r:
            qx, qy, qz = x, y, z
        else:
            f = r / size
            qx, qy, qz = c[0] + f * ox, c[1] + f * oy, c[2] + f * oz
    return qx, qy, qz, math.sqrt((x - qx) ** 2 + (y - qy) ** 2 + (z - qz) ** 2)


@njit(cache=True)
def nearest_solid(points, solids, near, dist):
    """For each row of points: the nearest point of any solid and its distance (ties: the
    lower solid, the ground first)."""
    for m in range(points.shape[0]):
        best = np.inf
        for s in range(solid_count(solids)):
            qx, qy, qz, d = point_to_solid(points[m, 0], points[m, 1], points[m, 2], solids, s)
            if d < best:
                best, near[m, 0], near[m, 1], near[m, 2] = d, qx, qy, qz
        dist[m] = best


@njit(cache=True)
def swept_distance(p0, delta, solids):
    """Least distance from the segment p0 → p0 + delta to any solid, and which solid."""
    best, which = np.inf, -1
    boxes = solids.box_min.shape[0]
    for s in range(solid_count(solids)):
        if s < boxes:
            d = _segment_box(p0, delta, solids.box_min[s], solids.box_max[s])
        else:
            c, r = solids.sphere_center[s - boxes], solids.sphere_radius[s - boxes]
            length2 = (delta**2).sum()
            t = 0.0 if length2 == 0 else ((c - p0) * delta).sum() / length2
            t = min(max(t, 0.0), 1.0)
            d = max(math.sqrt(((p0 + t * delta - c) ** 2).sum()) - r, 0.0)
        if d < best:
            best, which = d, s
    return best, which


@njit(cache=True)
def _segment_box(p0, delta, lo, hi):
    """Along the segment the squared distance to a box is piecewise quadratic in t, with
    breaks where a coordinate crosses a face plane: minimise each piece in closed form."""
    breaks = np.empty(8)
    breaks[0], breaks[7] = 0.0, 1.0
    for c in range(3):
        for m in range(2):
            bound = lo[c] if m == 0 else hi[c]
            t = (bound - p0[c]) / delta[c] if delta[c] != 0 else 1.0
            breaks[1 + 2 * c + m] = min(max(t, 0.0), 1.0) if math.isfinite(t) else 1.0
    breaks.sort()
    best = np.inf
    alpha, beta = np.zeros(3), np.zeros(3)
    for piece in range(7):
        start, end = breaks[piece], breaks[piece + 1]
        for c in range(3):
            mid = p0[c] + (start + end) / 2 * delta[c]
            outside = mid < lo[c] or mid > hi[c]
            alpha[c] = p0[c] - (lo[c] if mid < lo[c] else hi[c]) if outside else 0.0
            beta[c] = delta[c] if outside else 0.0
        bb, ab = (beta * beta).sum(), (alpha * beta).sum()
        t = min(max(-ab / bb if bb > 0 else start, start), end)
        best = min(best, ((alpha + beta * t) ** 2).sum())
    return math.sqrt(best)


@njit(cache=True)
def static_distances(points, solids):
    """Each point's distance to the nearest solid, (rows,)."""
    near, dist = np.empty_like(points), np.empty(points.shape[0])
    nearest_solid(points, solids, near, dist)
    return dist
