"""Distances to the map's solids (boxes, the ground first, then spheres) of reference, in
numpy (kernels/geometry.py's oracle); pybullet's own answers test both. ``world`` is
anything with the fields box_min, box_max, sphere_center and sphere_radius (a map, or the
kernels' Solids).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def static_distances(points: np.ndarray, world: Any) -> np.ndarray:
    return closest_static(points, world)[1]


def closest_static(points: np.ndarray, world: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nearest point of any solid to each point, its distance, and which solid (box s, or
    sphere B + t; ties: the lower): (n, 3), (n,), (n,)."""
    candidates = [
        np.clip(points, lo, hi) for lo, hi in zip(world.box_min, world.box_max, strict=True)
    ]
    candidates += [
        _sphere_point(points, centre, radius)
        for centre, radius in zip(world.sphere_center, world.sphere_radius, strict=True)
    ]
    if not candidates:  # no solid at all: nothing near, infinitely far
        return np.zeros_like(points), np.full(len(points), np.inf), np.full(len(points), -1)
    gaps = np.stack([_row_norm(points - c) for c in candidates], axis=1)
    which = gaps.argmin(axis=1)  # argmin: the lowest index of equals
    rows = np.arange(len(points))
    return np.stack(candidates, axis=1)[rows, which], gaps[rows, which], which


def _sphere_point(points: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    offset = points - centre
    dist = _row_norm(offset)[:, None]
    unit = np.divide(offset, dist, out=np.zeros_like(offset), where=dist > 0)
    return np.where(dist <= radius, points, centre + radius * unit)


def _row_norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("ij,ij->i", a, a))


def swept_static_distance(p0: np.ndarray, p1: np.ndarray, world: Any) -> np.ndarray:
    """Least distance from any point of each segment p0→p1 to any solid (exact), (n,)."""
    return swept_solid(p0, p1, world)[0]


def swept_solid(p0: np.ndarray, p1: np.ndarray, world: Any) -> tuple[np.ndarray, np.ndarray]:
    """That least distance, and the solid (box s, or sphere B + t) at which it is reached."""
    delta = p1 - p0
    gaps = [
        segment_box_distance(p0, delta, lo, hi)
        for lo, hi in zip(world.box_min, world.box_max, strict=True)
    ]
    gaps += [
        segment_sphere_distance(p0, delta, centre, radius)
        for centre, radius in zip(world.sphere_center, world.sphere_radius, strict=True)
    ]
    if not gaps:  # no solid at all
        return np.full(len(p0), np.inf), np.full(len(p0), -1)
    table = np.stack(gaps, axis=1)
    which = table.argmin(axis=1)
    return table[np.arange(len(p0)), which], which


# A tiny (even denormal) step overflows the divisions below; the results are clipped into
# the segment, so the overflow is harmless and silenced.


@np.errstate(all="ignore")
def segment_sphere_distance(
    p0: np.ndarray, delta: np.ndarray, centre: np.ndarray, radius: float
) -> np.ndarray:
    length2 = np.einsum("ij,ij->i", delta, delta)
    along = np.einsum("ij,ij->i", centre - p0, delta)
    t = np.clip(np.divide(along, length2, out=np.zeros_like(along), where=length2 > 0), 0, 1)
    return np.maximum(_row_norm(p0 + t[:, None] * delta - centre) - radius, 0.0)


@np.errstate(all="ignore")
def segment_box_distance(
    p0: np.ndarray, delta: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> np.ndarray:
    """Exact: along the segment the squared distance to a box is piecewise quadratic in t,
    with breaks where a coordinate crosses a face plane; minimise each piece in closed form."""
    crossings = np.concatenate([(lo - p0) / delta, (hi - p0) / delta], axis=1)
    crossings = np.where(np.isfinite(crossings), np.clip(crossings, 0, 1), 1.0)
    breaks = np.sort(
        np.concatenate([np.zeros((len(p0), 1)), crossings, np.ones((len(p0), 1))], 1), 1
    )
    start, end = breaks[:, :-1], breaks[:, 1:]  # (n, 7) pieces
    mid = p0[:, None, :] + ((start + end) / 2)[..., None] * delta[:, None, :]
    bound = np.where(mid < lo, lo, np.where(mid > hi, hi, np.nan))  # face plane per axis or none
    alpha = np.where(np.isnan(bound), 0.0, p0[:, None, :] - np.nan_to_num(bound))
    beta = np.where(np.isnan(bound), 0.0, np.broadcast_to(delta[:, None, :], alpha.shape))
    bb = np.einsum("npk,npk->np", beta, beta)
    ab = np.einsum("npk,npk->np", alpha, beta)
    t = np.divide(-ab, bb, out=start.copy(), where=bb > 0)
    t = np.clip(t, start, end)[..., None]
    excess = alpha + beta * t
    return np.sqrt(np.einsum("npk,npk->np", excess, excess).min(axis=1))
