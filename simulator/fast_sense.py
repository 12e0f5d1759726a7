"""Compiled (numba) senses of SPEC §2 for the dense path: one call senses a whole batch.

It computes what simulator.sensors computes with simulator.neighbours' dense tables
(tests/simulator/test_fast.py checks it), each pair measured once for both vehicles.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.fast_geometry import nearest_solid

# Rows of the sense table filled by sense_all, in this order.
SENSE_ROWS = (
    "getAvgVelocity",
    "getCenterNeighbors",
    "myClosestNeighbor",
    "getAwayVector",
    "getCloserVector",
    "getAvgHeading",
    "avoidVector",
    "centerVector",
    "getClosestObstacle",
    "getTargetPosition",
)


@njit(cache=True)
def sense_all(pos, vel, alive, reached, targets, radii, wants, solids, out):
    """out[s, k, i] for each sense s of SENSE_ROWS with wants[s] (out zeroed by the caller);
    radii = (sensor, r_crowded, r_isolated, d_min, d_comfort). Dead vehicles see nobody,
    and nobody sees them. Each pair is measured once and counted for both vehicles.
    solids = (box_min, box_max, sph_c, sph_r)."""
    n_trials, n = alive.shape
    if wants[8]:
        _obstacle_offsets(pos, radii[0], solids[0], solids[1], solids[2], solids[3], out)
    if wants[9]:
        _target_offsets(pos, reached, targets, out)
    r2 = radii**2
    for k in range(n_trials):
        counts = np.zeros((n, 5))  # all, away, closer, avoid, center
        sums = np.zeros((n, 7, 3))  # position, velocity, heading, away, closer, avoid, center
        best = np.full(n, np.inf)
        nearest = np.full(n, -1)
        for i in range(n):
            if not alive[k, i]:
                continue
            for j in range(i + 1, n):
                if not alive[k, j]:
                    continue
                dx = pos[k, j, 0] - pos[k, i, 0]
                dy = pos[k, j, 1] - pos[k, i, 1]
                dz = pos[k, j, 2] - pos[k, i, 2]
                d2 = dx * dx + dy * dy + dz * dz
                if d2 > r2[0]:
                    continue
                for side in range(2):
                    me, other = (i, j) if side == 0 else (j, i)
                    if d2 < best[me]:  # candidates come in index order: lowest index wins ties
                        best[me] = d2
                        nearest[me] = other
                    counts[me, 0] += 1
                    for c in range(3):
                        sums[me, 0, c] += pos[k, other, c]
                        sums[me, 1, c] += vel[k, other, c]
                    if wants[5]:
                        v = vel[k, other]
                        speed = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                        for c in range(3):
                            sums[me, 2, c] += vel[k, other, c] / speed
                    # away: < r_crowded, closer: > r_isolated, avoid: < d_min, center: > d_comfort
                    for subset, inside in enumerate(
                        (d2 < r2[1], d2 > r2[2], d2 < r2[3], d2 > r2[4])
                    ):
                        if inside:
                            counts[me, 1 + subset] += 1
                            for c in range(3):
                                sums[me, 3 + subset, c] += pos[k, other, c]
        _finish(pos, k, counts, sums, nearest, out)


@njit(cache=True)
def _target_offsets(pos, reached, targets, out):
    last = targets.shape[0] - 1
    for k in range(pos.shape[0]):
        for i in range(pos.shape[1]):
            g = min(reached[k, i], last)
            for c in range(3):
                out[9, k, i, c] = targets[g, c] - pos[k, i, c]


@njit(cache=True)
def _finish(pos, k, counts, sums, nearest, out):
    rows = (3, 4, 6, 7)  # away, closer, avoid, center
    signs = (-1.0, 1.0, -1.0, 1.0)  # away and avoid point from the others
    for i in range(counts.shape[0]):
        count = counts[i, 0]
        if count == 0:
            continue
        for c in range(3):
            out[0, k, i, c] = sums[i, 1, c] / count
            out[1, k, i, c] = sums[i, 0, c] / count - pos[k, i, c]
            out[2, k, i, c] = pos[k, nearest[i], c] - pos[k, i, c]
            out[5, k, i, c] = sums[i, 2, c] / count
        for s in range(4):
            if counts[i, 1 + s] > 0:
                for c in range(3):
                    mean = sums[i, 3 + s, c] / counts[i, 1 + s]
                    out[rows[s], k, i, c] = signs[s] * (mean - pos[k, i, c])


@njit(cache=True)
def _obstacle_offsets(pos, radius, box_min, box_max, sph_c, sph_r, out):
    flat = pos.reshape(-1, 3)
    near, dist = np.empty_like(flat), np.empty(flat.shape[0])
    nearest_solid(flat, box_min, box_max, sph_c, sph_r, near, dist)
    table = out[8].reshape(-1, 3)
    for m in range(flat.shape[0]):
        if dist[m] <= radius:
            for c in range(3):
                table[m, c] = near[m, c] - flat[m, c]
