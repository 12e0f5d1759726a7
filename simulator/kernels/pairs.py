"""Compiled search for the pairs of vehicles near enough to sense or touch each other.

Every later kernel loops over this list instead of over all n² pairs. The list holds the
flat rows (k·n + i, k·n + j) of live vehicles i < j of the same trial k whose centres are
within the radius, ordered by i, then j, whichever search found them, so that sums over
neighbours are added in one order and both searches give the same bits. Small swarms try
all pairs; large ones sort their vehicles into cells of the radius's size (a uniform
grid, O(n) for a swarm of bounded density) and look only in the 27 cells around each.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.kernels.types import Array

_FAR = 2.0**40  # cell coordinates are clamped here: no float-to-int overflow, still distinct
_ROOM = 1 << 20  # pairs the all-pairs search makes room for at once (16 MB), else it counts


@njit(cache=True, inline="always")
def find_pairs(pos: Array, alive: Array, radius: float, grid: bool) -> tuple[Array, Array]:
    """(first, second) flat rows of the pairs within ``radius``, as the module says."""
    n_trials, n = alive.shape
    if not grid:
        most = n_trials * n * (n - 1) // 2
        count = 0
        if most > _ROOM:  # count first rather than allocate room for every pair
            for k in range(n_trials):
                count += _all_pairs(pos[k], alive[k], radius, k * n, None, None, 0)
            most, count = count, 0
        first, second = np.empty(most, np.int64), np.empty(most, np.int64)
        for k in range(n_trials):
            count = _all_pairs(pos[k], alive[k], radius, k * n, first, second, count)
        return first[:count], second[:count]
    first = np.empty(max(64, 8 * n * n_trials), np.int64)
    second = np.empty_like(first)
    count = 0
    for k in range(n_trials):
        first, second, count = _grid_pairs(pos[k], alive[k], radius, k * n, first, second, count)
    return first[:count], second[:count]


@njit(cache=True, inline="always")
def _all_pairs(
    pos: Array,
    alive: Array,
    radius: float,
    offset: int,
    first: Array | None,
    second: Array | None,
    count: int,
) -> int:
    """Append trial's pairs at ``count`` and return the new count (only count them when
    ``first`` is None)."""
    r2 = radius * radius
    n = alive.shape[0]
    for i in range(n):
        if not alive[i]:
            continue
        for j in range(i + 1, n):
            if not alive[j]:
                continue
            dx, dy, dz = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1], pos[j, 2] - pos[i, 2]
            if dx * dx + dy * dy + dz * dz <= r2:
                if first is not None and second is not None:
                    first[count], second[count] = offset + i, offset + j
                count += 1
    return count


@njit(cache=True)
def _grid_pairs(
    pos: Array, alive: Array, radius: float, offset: int, first: Array, second: Array, count: int
) -> tuple[Array, Array, int]:
    """Append the trial's pairs found through its cells (see _cells); vehicles are visited
    cell by cell, so the cells each one looks into are those its predecessor just used,
    then each vehicle's pairs are moved to their place in index order."""
    n = alive.shape[0]
    live = np.flatnonzero(alive)
    if live.shape[0] < 2:
        return first, second, count
    start, dense, lo, dims, size, idx, near_pos, near_cell = _cells(pos, live, radius)
    r2 = radius * radius
    found = np.empty(live.shape[0], np.int64)
    group_start, group_len = np.zeros(n, np.int64), np.zeros(n, np.int64)
    temp = np.empty(max(64, 8 * live.shape[0]), np.int64)
    used = 0
    for slot in range(idx.shape[0]):
        i = idx[slot]
        x, y, z = near_pos[slot, 0], near_pos[slot, 1], near_pos[slot, 2]
        m = 0
        for ox in range(-1, 2):
            for oy in range(-1, 2):
                for oz in range(-1, 2):
                    cx = near_cell[slot, 0] + ox
                    cy = near_cell[slot, 1] + oy
                    cz = near_cell[slot, 2] + oz
                    k = _key(cx, cy, cz, dense, lo, dims, size)
                    if k < 0:
                        continue  # beyond the occupied box: an empty cell
                    for other in range(start[k], start[k + 1]):
                        if not dense and (
                            near_cell[other, 0] != cx
                            or near_cell[other, 1] != cy
                            or near_cell[other, 2] != cz
                        ):
                            continue  # another cell in the same bucket (rare)
                        j = idx[other]
                        dx, dy = near_pos[other, 0] - x, near_pos[other, 1] - y
                        dz = near_pos[other, 2] - z
                        found[m] = j  # kept only if later and near: no branch to mispredict
                        m += (j > i) & (dx * dx + dy * dy + dz * dz <= r2)
        _insertion_sort(found, m)  # a few candidates: no call into numpy's sort
        if used + m > temp.shape[0]:
            temp = _grown_one(temp, used, used + m)
        group_start[i], group_len[i] = used, m
        temp[used : used + m] = found[:m]
        used += m
    if count + used > first.shape[0]:
        first, second = _grown(first, second, count, count + used)
    for i in range(n):
        for s in range(group_start[i], group_start[i] + group_len[i]):
            first[count], second[count] = offset + i, offset + temp[s]
            count += 1
    return first, second, count


@njit(cache=True)
def _cells(pos: Array, live: Array, radius: float) -> tuple:
    """The live vehicles sorted by their cell (cells of the radius's side): the cell table
    ``start`` (cell k holds the sorted slots start[k] … start[k + 1] − 1), how cells map to
    k, and the vehicles' indices, positions and cells in that order. Cells are numbered
    densely over the box the swarm occupies (row by row, so that neighbours are near in
    memory) while that box is small, else hashed."""
    nl = live.shape[0]
    cells = np.empty((nl, 3), np.int64)
    for a in range(nl):
        for c in range(3):
            cells[a, c] = int(min(max(math.floor(pos[live[a], c] / radius), -_FAR), _FAR))
    lo, hi = cells[0].copy(), cells[0].copy()
    for a in range(nl):
        for c in range(3):
            lo[c], hi[c] = min(lo[c], cells[a, c]), max(hi[c], cells[a, c])
    dims = hi - lo + 1
    dense = float(dims[0]) * float(dims[1]) * float(dims[2]) <= max(8.0 * nl, 4096.0)
    size = 1
    if dense:
        size = dims[0] * dims[1] * dims[2]
    else:
        while size < 2 * nl:
            size *= 2
    key_of = np.empty(nl, np.int64)
    start = np.zeros(size + 1, np.int64)
    for a in range(nl):
        key_of[a] = _key(cells[a, 0], cells[a, 1], cells[a, 2], dense, lo, dims, size)
        start[key_of[a] + 1] += 1
    for k in range(size):
        start[k + 1] += start[k]
    fill = start[:-1].copy()
    idx = np.empty(nl, np.int64)
    near_pos, near_cell = np.empty((nl, 3)), np.empty((nl, 3), np.int64)
    for a in range(nl):  # in index order: each cell lists its vehicles by index
        slot = fill[key_of[a]]
        fill[key_of[a]] += 1
        idx[slot] = live[a]
        for c in range(3):
            near_pos[slot, c] = pos[live[a], c]
            near_cell[slot, c] = cells[a, c]
    return start, dense, lo, dims, size, idx, near_pos, near_cell


@njit(cache=True)
def _insertion_sort(values: Array, m: int) -> None:
    for k in range(1, m):
        v, j = values[k], k - 1
        while j >= 0 and values[j] > v:
            values[j + 1] = values[j]
            j -= 1
        values[j + 1] = v


@njit(inline="always")
def _key(cx: int, cy: int, cz: int, dense: bool, lo: Array, dims: Array, size: int) -> int:
    """The cell table's index of cell (cx, cy, cz); −1 for a cell outside the dense box."""
    if not dense:
        return ((cx * 73856093) ^ (cy * 19349663) ^ (cz * 83492791)) & (size - 1)
    x, y, z = cx - lo[0], cy - lo[1], cz - lo[2]
    if x < 0 or y < 0 or z < 0 or x >= dims[0] or y >= dims[1] or z >= dims[2]:
        return -1
    return x + dims[0] * (y + dims[1] * z)


@njit(cache=True)
def _grown_one(values: Array, count: int, needed: int) -> Array:
    grown = np.empty(max(needed, 2 * values.shape[0]), np.int64)
    grown[:count] = values[:count]
    return grown


@njit(cache=True)
def _grown(first: Array, second: Array, count: int, needed: int) -> tuple[Array, Array]:
    """The buffers with room for ``needed`` pairs, the first ``count`` kept."""
    size = max(needed, 2 * first.shape[0])
    grown_first, grown_second = np.empty(size, np.int64), np.empty(size, np.int64)
    grown_first[:count], grown_second[:count] = first[:count], second[:count]
    return grown_first, grown_second
