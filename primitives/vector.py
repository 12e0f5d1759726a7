"""The vector functions of the primitive set, vectorised over (n, 3) arrays.

Every function acts row by row, so one call serves a whole swarm. Callers that may feed
non-finite values should wrap the call in ``np.errstate(all="ignore")``; the functions
themselves never raise on bad numbers, they propagate them (SPEC §5 step 2 decides).
"""

from __future__ import annotations

import numpy as np

# Below this norm a vector counts as zero for the protected operations (SPEC §2).
EPS = 1e-12


def norm(a: np.ndarray) -> np.ndarray:
    """Row norms of an (n, 3) array as an (n, 1) column, ready to broadcast."""
    return np.sqrt(np.einsum("ij,ij->i", a, a))[:, None]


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
    return np.cross(a, b)


def normalize(a: np.ndarray) -> np.ndarray:
    """a scaled to unit length; zero where a is (nearly) zero."""
    n = norm(a)
    n[n < EPS] = np.inf  # a finite row over infinity is zero
    return a / n
