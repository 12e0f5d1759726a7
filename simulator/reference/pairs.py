"""The pair list of reference: every pair tried, in numpy (kernels/pairs.py's oracle)."""

from __future__ import annotations

import numpy as np


def find_pairs(pos: np.ndarray, alive: np.ndarray, radius: float, grid: bool = False) -> tuple:
    """Flat rows (k·n + i, k·n + j) of live i < j of trial k within ``radius``, by i then j;
    ``grid`` is the kernels' choice of search and changes nothing here."""
    n_trials, n = alive.shape
    diff = pos[:, None, :, :] - pos[:, :, None, :]
    d2 = np.einsum("kijc,kijc->kij", diff, diff)
    upper = np.triu(np.ones((n, n), bool), k=1)
    near = upper & alive[:, :, None] & alive[:, None, :] & (d2 <= radius * radius)
    k, i, j = np.nonzero(near)  # row-major: by trial, then i, then j
    return (k * n + i).astype(np.int64), (k * n + j).astype(np.int64)
