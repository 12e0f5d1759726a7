"""The vector functions of the primitive set in plain numpy: the reference implementation.

Every function acts row by row on (n, 3) arrays. :mod:`primitives.vector` serves these, or
the compiled loops of :mod:`primitives.compiled` that compute the same values faster.
Callers that may feed non-finite values should wrap the call in
``np.errstate(all="ignore")``; the functions never raise on bad numbers, they propagate
them (SPEC §5 step 2 decides).
"""

from __future__ import annotations

import numpy as np

# Below this norm a vector counts as zero for the protected operations (SPEC §2).
EPS = 1e-12


def norm(a: np.ndarray) -> np.ndarray:
    """Row norms of an (n, 3) array as an (n, 1) column, ready to broadcast."""
    sq = a * a
    return np.sqrt((sq[:, 0] + sq[:, 1]) + sq[:, 2])[:, None]  # the compiled loops' order


def vAdd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a + b


def vSub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a - b


def vMult(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a scaled by the length of b."""
    return a * norm(b)


def vDiv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a divided by the length of b; a itself where b is (nearly) zero."""
    n = norm(b)
    n[n < EPS] = 1.0  # in place: the controller's time is mostly calls like this one
    return a / n


def vCross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=1)


def normalize(a: np.ndarray) -> np.ndarray:
    """a scaled to unit length; zero where a is (nearly) zero."""
    n = norm(a)
    n[n < EPS] = np.inf  # a finite row over infinity is zero
    return a / n
