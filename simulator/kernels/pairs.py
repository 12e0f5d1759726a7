"""Compiled search for the pairs of vehicles near enough to sense or touch each other.

Every later kernel loops over this list instead of over all n² pairs. The list holds the
flat rows (k·n + i, k·n + j) of live vehicles i < j of the same trial k whose centres are
within the radius, ordered by i, then j, whichever search found them, so that sums over
neighbours are added in one order and both searches give the same bits. Small swarms try
all pairs; large ones hash their vehicles into cells of the radius's size (a uniform grid,
O(n) for a swarm of bounded density) and look only in the 27 cells around each vehicle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_FAR = 2.0**40  # cell coordinates are clamped here: no float-to-int overflow, still distinct


@njit(cache=True)
def find_pairs(pos, alive, radius, grid):
    """(first, second) flat rows of the pairs within ``radius``, as the module says."""
    n_trials, n = alive.shape
    if not grid:
        count = 0
        for k in range(n_trials):
            count += _all_pairs(pos[k], alive[k], radius, k * n, None, None, 0)
        first, second = np.empty(count, np.int64), np.empty(count, np.int64)
        count = 0
        for k in range(n_trials):
            count = _all_pairs(pos[k], alive[k], radius, k * n, first, second, count)
        return first, second
    first = np.empty(max(64, 8 * n * n_trials), np.int64)
    second = np.empty_like(first)
    count = 0
    for k in range(n_trials):
        first, second, count = _grid_pairs(pos[k], alive[k], radius, k * n, first, second, count)
    return first[:count], second[:count]


@njit(cache=True)
def _all_pairs(pos, alive, radius, offset, first, second, count):
    """Append trial's pairs at ``count`` and return the new count (only count them when
    ``first`` is None)."""
    r2 = radius * radius
    n = alive.shape[0]
    for i in range(n):
        if not alive[i]:
            continue
        for j in range(i + 1, n):
            if alive[j] and _gap2(pos, i, j) <= r2:
                if first is not None:
                    first[count], second[count] = offset + i, offset + j
                count += 1
    return count


@njit(cache=True)
def _grid_pairs(pos, alive, radius, offset, first, second, count):
    n = alive.shape[0]
    cells = np.empty((n, 3), np.int64)
    for i in range(n):
        for c in range(3):
            cells[i, c] = int(min(max(math.floor(pos[i, c] / radius), -_FAR), _FAR))
    size = 1
    while size < 2 * n:
        size *= 2
    start, members = _buckets(cells, alive, size)
    r2 = radius * radius
    found = np.empty(n, np.int64)
    for i in range(n):
        if not alive[i]:
            continue
        m = 0
        for dx in range(-1, 2):
            for dy in range(-1, 2):
                for dz in range(-1, 2):
                    cx, cy, cz = cells[i, 0] + dx, cells[i, 1] + dy, cells[i, 2] + dz
                    b = _bucket(cx, cy, cz, size)
                    for slot in range(start[b], start[b + 1]):
                        j = members[slot]
                        same = cells[j, 0] == cx and cells[j, 1] == cy and cells[j, 2] == cz
                        if j > i and same and _gap2(pos, i, j) <= r2:
                            found[m] = j
                            m += 1
        found[:m].sort()
        if count + m > first.shape[0]:
            first, second = _grown(first, second, count, count + m)
        for s in range(m):
            first[count], second[count] = offset + i, offset + found[s]
            count += 1
    return first, second, count


@njit(cache=True)
def _buckets(cells, alive, size):
    """Live vehicles sorted by their cell's bucket: bucket b holds members[start[b]:start[b+1]]."""
    n = cells.shape[0]
    start = np.zeros(size + 1, np.int64)
    bucket = np.empty(n, np.int64)
    for i in range(n):
        if alive[i]:
            bucket[i] = _bucket(cells[i, 0], cells[i, 1], cells[i, 2], size)
            start[bucket[i] + 1] += 1
    for b in range(size):
        start[b + 1] += start[b]
    fill = start[:-1].copy()
    members = np.empty(start[size], np.int64)
    for i in range(n):
        if alive[i]:
            members[fill[bucket[i]]] = i
            fill[bucket[i]] += 1
    return start, members


@njit(inline="always")
def _bucket(cx, cy, cz, size):
    return ((cx * 73856093) ^ (cy * 19349663) ^ (cz * 83492791)) & (size - 1)


@njit(inline="always")
def _gap2(pos, i, j):
    dx, dy, dz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1], pos[j, 2] - pos[i, 2]
    return dx * dx + dy * dy + dz * dz


@njit(cache=True)
def _grown(first, second, count, needed):
    """The buffers with room for ``needed`` pairs, the first ``count`` kept."""
    size = max(needed, 2 * first.shape[0])
    grown_first, grown_second = np.empty(size, np.int64), np.empty(size, np.int64)
    grown_first[:count], grown_second[:count] = first[:count], second[:count]
    return grown_first, grown_second
