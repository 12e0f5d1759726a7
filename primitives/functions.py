"""The vector functions of the primitive set (docs/model.md §2), each declared once here.

Each function has two forms side by side: its numpy form, on (n, 3) arrays, which is the
reference and what a controller module's ``control(s)`` calls; and its row form, on one
vehicle's 3-tuples, compiled by numba, from which :mod:`primitives.operations` derives the
compiled array loops and the simulator's register machine; every row form takes four rows
and ignores those past its function's arity. The row form computes exactly
what the numpy form computes, operation for operation (the norm as ((x² + y²) + z²), the
same protection threshold), so both give the same bits; a test holds them to it. Adding a
function to the primitive set is one block here: the converter's grammar, its code
generation, the GP engine and the simulator take it from :data:`FORMS`.

Bad numbers propagate, never raise (numpy: under ``np.errstate(all="ignore")``; rows:
``error_model="numpy"``): the simulator judges them (docs/model.md §5 step 2).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit

from primitives.numba_cache import ensure_a_cache

EPS = 1e-12  # below this norm a vector counts as zero for the protected operations

Vec3 = tuple[float, float, float]
ensure_a_cache(Path(__file__))  # before the first kernel is declared
_row = njit(cache=True, error_model="numpy", nogil=True, inline="always")


@dataclass(frozen=True)
class Forms:
    """One vector function: its name, arity, meaning, and its two forms."""

    name: str
    arity: int
    doc: str
    numpy: Callable[..., np.ndarray]
    row: Callable[..., Vec3]  # compiled, on four rows: a function ignores those past its arity
    array: str  # the array form control(s) uses: "numpy", or "compiled" (the row form, looped)


FORMS: list[Forms] = []


def declare(
    numpy_form: Callable[..., np.ndarray], arity: int, doc: str, array: str = "compiled"
) -> Callable[[Callable[..., Vec3]], Callable[..., Vec3]]:
    """Register ``numpy_form`` with the row form the decorated function gives."""

    def register(row_form: Callable[..., Vec3]) -> Callable[..., Vec3]:
        compiled = _row(row_form)
        FORMS.append(Forms(numpy_form.__name__, arity, doc, numpy_form, compiled, array))
        return compiled

    return register


def norm(a: np.ndarray) -> np.ndarray:
    """Row norms of an (n, 3) array as an (n, 1) column, ready to broadcast."""
    sq = a * a
    return np.sqrt((sq[:, 0] + sq[:, 1]) + sq[:, 2])[:, None]


@_row
def _norm(a: Vec3) -> float:
    return np.sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2])


def vAdd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a + b


@declare(vAdd, 2, "a + b", array="numpy")  # one numpy call beats a compiled loop here
def _vAdd(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vSub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a - b


@declare(vSub, 2, "a - b", array="numpy")
def _vSub(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vMult(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a scaled by the length of b."""
    return a * norm(b)


@declare(vMult, 2, "a scaled by |b|")
def _vMult(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    n = _norm(b)
    return (a[0] * n, a[1] * n, a[2] * n)


def vDiv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a divided by the length of b; a itself where b is (nearly) zero."""
    n = norm(b)
    n[n < EPS] = 1.0
    return a / n


@declare(vDiv, 2, "a divided by |b|; a when |b| is zero")
def _vDiv(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    n = _norm(b)
    if n < EPS:
        n = 1.0
    return (a[0] / n, a[1] / n, a[2] / n)


def vCross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=1)


@declare(vCross, 2, "a x b")
def _vCross(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a: np.ndarray) -> np.ndarray:
    """a scaled to unit length; zero where a is (nearly) zero."""
    n = norm(a)
    n[n < EPS] = np.inf  # a finite row over infinity is zero (of the row's sign)
    return a / n


@declare(normalize, 1, "a / |a|; zero when a is zero")
def _normalize(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    n = _norm(a)
    if n < EPS:
        n = np.inf
    return (a[0] / n, a[1] / n, a[2] / n)


def ifLess(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Row by row, c where a is shorter than b, else d (conditional control)."""
    return np.where(norm(a) < norm(b), c, d)


@declare(ifLess, 4, "c where |a| < |b|, else d")
def _ifLess(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Vec3:
    return c if _norm(a) < _norm(b) else d
