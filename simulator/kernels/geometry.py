"""Compiled distances from points and segments to the map's solids (boxes, then spheres).

Solid s < B is box s (box 0 is the ground), solid B + t is sphere t. Loops over rows read
the solids' arrays themselves and hand points and corners to the helpers as 3-tuples:
numba passes a tuple of floats in registers, but an array (or a NamedTuple holding arrays)
as a reference-counted struct, which costs a per-row helper call more than its arithmetic.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.inputs import Solids
from simulator.kernels.types import Array, Vec3


@njit(inline="always")
def row3(a: Array, m: int) -> Vec3:
    return (a[m, 0], a[m, 1], a[m, 2])


@njit(inline="always")
def box_point(x: Vec3, lo: Vec3, hi: Vec3) -> tuple[float, float, float, float]:
    """Nearest point of the box [lo, hi] to x, and its distance, as (qx, qy, qz, d)."""
    qx = min(max(x[0], lo[0]), hi[0])
    qy = min(max(x[1], lo[1]), hi[1])
    qz = min(max(x[2], lo[2]), hi[2])
    return qx, qy, qz, math.sqrt((x[0] - qx) ** 2 + (x[1] - qy) ** 2 + (x[2] - qz) ** 2)


@njit(inline="always")
def ball_point(x: Vec3, c: Vec3, r: float) -> tuple[float, float, float, float]:
    """Nearest point of the ball (c, r) to x, and its distance."""
    ox, oy, oz = x[0] - c[0], x[1] - c[1], x[2] - c[2]
    size = math.sqrt(ox * ox + oy * oy + oz * oz)
    if size <= r:
        return x[0], x[1], x[2], 0.0
    f = r / size
    qx, qy, qz = c[0] + f * ox, c[1] + f * oy, c[2] + f * oz
    return qx, qy, qz, math.sqrt((x[0] - qx) ** 2 + (x[1] - qy) ** 2 + (x[2] - qz) ** 2)


@njit(cache=True)
def nearest_solid(points: Array, solids: Solids, near: Array, dist: Array, which: Array) -> None:
    """For each row of points: the nearest point of any solid, its distance and which solid
    it is (box s, or sphere B + t; ties: the lower solid, the ground first)."""
    box_min, box_max = solids.box_min, solids.box_max
    sph_c, sph_r = solids.sphere_center, solids.sphere_radius
    boxes = box_min.shape[0]
    for m in range(points.shape[0]):
        x = row3(points, m)
        best = np.inf
        which[m] = -1  # no solid at all (a map without obstacles and a penetrable ground)
        for s in range(boxes):
            q = box_point(x, row3(box_min, s), row3(box_max, s))
            if q[3] < best:
                best, near[m, 0], near[m, 1], near[m, 2] = q[3], q[0], q[1], q[2]
                which[m] = s
        for s in range(sph_r.shape[0]):
            q = ball_point(x, row3(sph_c, s), sph_r[s])
            if q[3] < best:
                best, near[m, 0], near[m, 1], near[m, 2] = q[3], q[0], q[1], q[2]
                which[m] = boxes + s
        dist[m] = best


@njit(cache=True)
def static_distances(points: Array, solids: Solids) -> Array:
    """Each point's distance to the nearest solid, (rows,)."""
    near, dist = np.empty_like(points), np.empty(points.shape[0])
    nearest_solid(points, solids, near, dist, np.empty(points.shape[0], np.int64))
    return dist


@njit(cache=True)
def swept_distance(p0: Vec3, delta: Vec3, solids: Solids) -> tuple[float, int]:
    """Least distance from the segment p0 → p0 + delta (3-tuples) to any solid, and which
    solid (box s, or sphere B + t)."""
    best, which = np.inf, -1
    box_min, box_max = solids.box_min, solids.box_max
    sph_c, sph_r = solids.sphere_center, solids.sphere_radius
    boxes = box_min.shape[0]
    for s in range(boxes):
        d = _segment_box(p0, delta, row3(box_min, s), row3(box_max, s))
        if d < best:
            best, which = d, s
    length2 = delta[0] ** 2 + delta[1] ** 2 + delta[2] ** 2
    for s in range(sph_r.shape[0]):
        c = row3(sph_c, s)
        along = (c[0] - p0[0]) * delta[0] + (c[1] - p0[1]) * delta[1] + (c[2] - p0[2]) * delta[2]
        t = 0.0 if length2 == 0 else min(max(along / length2, 0.0), 1.0)
        x = (p0[0] + t * delta[0], p0[1] + t * delta[1], p0[2] + t * delta[2])
        d = ball_point(x, c, sph_r[s])[3]
        if d < best:
            best, which = d, boxes + s
    return best, which


@njit(cache=True)
def _segment_box(p0: Vec3, delta: Vec3, lo: Vec3, hi: Vec3) -> float:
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
