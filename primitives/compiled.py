"""Compiled (numba) row loops for the vector functions whose numpy form costs most.

A controller calls these thousands of times per evaluation on arrays of about a hundred
rows, where numpy's per-call overhead (a norm, a mask, a divide) dominates; one compiled
loop costs a fraction of it. Each computes exactly what :mod:`primitives.vector`'s numpy
reference computes (the norm as ((x² + y²) + z²), the same protection threshold); a test
holds them bit for bit to it. ``error_model="numpy"``: bad numbers propagate, never raise.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from primitives.numba_cache import refresh
from primitives.vector_numpy import EPS

_HERE = Path(__file__).parent
refresh(_HERE, [_HERE / "compiled.py", _HERE / "vector_numpy.py"])  # EPS is compiled in

_jit = njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _row_norm(b: np.ndarray, i: int) -> float:
    return np.sqrt(b[i, 0] * b[i, 0] + b[i, 1] * b[i, 1] + b[i, 2] * b[i, 2])


@_jit
def _check(a: np.ndarray, b: np.ndarray) -> None:
    if a.ndim != 2 or a.shape[1] != 3 or a.shape != b.shape:
        raise ValueError("vector functions take two arrays of the same (n, 3) shape")


@_jit
def vMult(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    _check(a, b)
    out = np.empty(a.shape, dtype=np.float64)
    for i in range(a.shape[0]):
        n = _row_norm(b, i)
        for j in range(3):
            out[i, j] = a[i, j] * n
    return out


@_jit
def vDiv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    _check(a, b)
    out = np.empty(a.shape, dtype=np.float64)
    for i in range(a.shape[0]):
        n = _row_norm(b, i)
        if n < EPS:  # protected: a itself
            n = 1.0
        for j in range(3):
            out[i, j] = a[i, j] / n
    return out


@_jit
def vCross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    _check(a, b)
    out = np.empty(a.shape, dtype=np.float64)
    for i in range(a.shape[0]):
        out[i, 0] = a[i, 1] * b[i, 2] - a[i, 2] * b[i, 1]
        out[i, 1] = a[i, 2] * b[i, 0] - a[i, 0] * b[i, 2]
        out[i, 2] = a[i, 0] * b[i, 1] - a[i, 1] * b[i, 0]
    return out


@_jit
def normalize(a: np.ndarray) -> np.ndarray:
    _check(a, a)
    out = np.empty(a.shape, dtype=np.float64)
    for i in range(a.shape[0]):
        n = _row_norm(a, i)
        for j in range(3):
            out[i, j] = 0.0 if n < EPS else a[i, j] / n
    return out
