"""Compiled (numba) geometry of the map's solids, as simulator.geometry computes it in numpy.

The kernels here and in fast_sense / fast_step index scalars (pos[k, i, c]) and loop inside
one call per step (or per trial): numba passes every array argument of a call as a
reference-counted struct, so a helper called per vehicle or per pair with arrays costs more
than its arithmetic.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def nearest_solid(points, box_min, box_max, sph_c, sph_r, near, dist):
    """For each row of points: the nearest point of any solid and its distance (ties: the
    first solid, the ground), as geometry.closest_static."""
    for m in range(points.shape[0]):
        x, y, z = points[m, 0], points[m, 1], points[m, 2]
        best = np.inf
        for b in range(box_min.shape[0]):
            qx = min(max(x, box_min[b, 0]), box_max[b, 0])
            qy = min(max(y, box_min[b, 1]), box_max[b, 1])
            qz = min(max(z, box_min[b, 2]), box_max[b, 2])
            d = math.sqrt((x - qx) ** 2 + (y - qy) ** 2 + (z - qz) ** 2)
            if d < best:
                best, near[m, 0], near[m, 1], near[m, 2] = d, qx, qy, qz
        for s in range(sph_c.shape[0]):
            ox, oy, oz = x - sph_c[s, 0], y - sph_c[s, 1], z - sph_c[s, 2]
            r = math.sqrt(ox * ox + oy * oy + oz * oz)
            f = 0.0 if r <= sph_r[s] else sph_r[s] / r
            qx, qy, qz = (
                (x, y, z)
                if r <= sph_r[s]
                else (sph_c[s, 0] + f * ox, sph_c[s, 1] + f * oy, sph_c[s, 2] + f * oz)
            )
            d = math.sqrt((x - qx) ** 2 + (y - qy) ** 2 + (z - qz) ** 2)
            if d < best:
                best, near[m, 0], near[m, 1], near[m, 2] = d, qx, qy, qz
        dist[m] = best


@njit(cache=True)
def swept_distance(p0, delta, box_min, box_max, sph_c, sph_r):
    """Least distance from the segment p0 → p0 + delta to any solid (as geometry.py)."""
    best = np.inf
    for b in range(box_min.shape[0]):
        best = min(best, _segment_box(p0, delta, box_min[b], box_max[b]))
    for s in range(sph_c.shape[0]):
        length2 = (delta**2).sum()
        t = 0.0 if length2 == 0 else ((sph_c[s] - p0) * delta).sum() / length2
        t = min(max(t, 0.0), 1.0)
        gap = math.sqrt(((p0 + t * delta - sph_c[s]) ** 2).sum()) - sph_r[s]
        best = min(best, max(gap, 0.0))
    return best


@njit(cache=True)
def _segment_box(p0, delta, lo, hi):
    """Piecewise-quadratic minimum, as geometry.segment_box_distance (rarely called)."""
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
