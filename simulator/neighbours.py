"""Who is near whom, per trial: dense (K, n, n) tables for small swarms, a k-d tree for large.

Both give the same answers (tests/simulator/test_sensors.py checks it): a neighbourhood is
the other live vehicles of the same trial whose centre is within the radius. Means are
over that set (or a sub-set by distance), zero where it is empty; the closest neighbour is
the one of least distance, the lowest index among equals.
"""

from __future__ import annotations

import numpy as np


class DenseNeighbours:
    """All pairs of each trial at once; cheap while n is small (n = 20: 400 pairs a trial)."""

    def __init__(self, pos: np.ndarray, alive: np.ndarray, radius: float) -> None:
        k, n, _ = pos.shape
        self.pos = pos
        self.diff = pos[:, None, :, :] - pos[:, :, None, :]  # [k, i, j] = p_j - p_i
        self.dist2 = np.einsum("kijc,kijc->kij", self.diff, self.diff)
        self.live_pairs = alive[:, None, :] & alive[:, :, None] & ~np.eye(n, dtype=bool)
        self.mask = self.live_pairs & (self.dist2 <= radius * radius)

    def mean_of(self, values: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        """Mean of values[j] over each vehicle's set, and where the set is non-empty."""
        weights = (self.mask if mask is None else mask).astype(float)
        count = weights.sum(axis=2)
        mean = (weights @ values) / np.maximum(count, 1.0)[..., None]
        return mean, count > 0

    def closer_than(self, r: float) -> np.ndarray:
        return self.mask & (self.dist2 < r * r)

    def farther_than(self, r: float) -> np.ndarray:
        return self.mask & (self.dist2 > r * r)

    def closest_offset(self) -> np.ndarray:
        """Nearest neighbour's position minus own, zero with no neighbour."""
        d2 = np.where(self.mask, self.dist2, np.inf)
        nearest = d2.argmin(axis=2)
        offset = np.take_along_axis(self.diff, nearest[..., None, None], axis=2)[:, :, 0]
        return np.where(self.mask.any(axis=2)[..., None], offset, 0.0)


class TreeNeighbours:
    """Pairs within the radius found by one k-d tree per trial: O(n log n) rather than n²."""

    def __init__(self, pos: np.ndarray, alive: np.ndarray, radius: float) -> None:
        self.shape = pos.shape
        self.pos = pos
        flat = pos.reshape(-1, 3)
        firsts, seconds = [], []
        for k in range(pos.shape[0]):
            live = np.flatnonzero(alive[k])
            pairs = kdtree()(pos[k, live]).query_pairs(radius, output_type="ndarray")
            base = k * pos.shape[1]
            firsts.append(live[pairs[:, 0]] + base)
            seconds.append(live[pairs[:, 1]] + base)
        a, b = np.concatenate(firsts), np.concatenate(seconds)
        self.i, self.j = np.concatenate([a, b]), np.concatenate([b, a])
        self.offset = flat[self.j] - flat[self.i]
        self.dist2 = np.einsum("mc,mc->m", self.offset, self.offset)
        self.mask = self.dist2 <= radius * radius  # the tree's own test is the same, kept exact

    def mean_of(self, values: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        sel = self.mask if mask is None else mask
        i, j, size = self.i[sel], self.j[sel], self.shape[0] * self.shape[1]
        flat = values.reshape(-1, 3)
        count = np.bincount(i, minlength=size).astype(float)
        sums = np.stack([np.bincount(i, flat[j, c], minlength=size) for c in range(3)], axis=1)
        mean = sums / np.maximum(count, 1.0)[:, None]
        return mean.reshape(self.shape), (count > 0).reshape(self.shape[:2])

    def closer_than(self, r: float) -> np.ndarray:
        return self.mask & (self.dist2 < r * r)

    def farther_than(self, r: float) -> np.ndarray:
        return self.mask & (self.dist2 > r * r)

    def closest_offset(self) -> np.ndarray:
        i, j, d2 = self.i[self.mask], self.j[self.mask], self.dist2[self.mask]
        order = np.lexsort((j, d2, i))
        i, j = i[order], j[order]
        first = np.r_[True, i[1:] != i[:-1]] if len(i) else np.zeros(0, bool)
        flat = self.pos.reshape(-1, 3)
        out = np.zeros_like(flat)
        out[i[first]] = flat[j[first]] - flat[i[first]]
        return out.reshape(self.shape)


def neighbours(pos: np.ndarray, alive: np.ndarray, radius: float, dense: bool):
    return (DenseNeighbours if dense else TreeNeighbours)(pos, alive, radius)


def kdtree():
    """scipy.spatial's k-d tree, imported on first use: small swarms never need it."""
    from scipy.spatial import cKDTree

    return cKDTree
