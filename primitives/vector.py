"""The vector functions of the primitive set as a controller module calls them, on (n, 3)
arrays, one call for a whole swarm: each function's array form from
:mod:`primitives.operations` (its compiled row loop, or its numpy form where one numpy call
is faster). Both give the bits of the numpy reference in :mod:`primitives.functions`.
Callers that may feed non-finite values should wrap the call in ``np.errstate(all="ignore")``.

>>> import numpy as np
>>> vMult(np.array([[1.0, 2.0, 3.0]]), np.array([[3.0, 0.0, 4.0]])).tolist()
[[5.0, 10.0, 15.0]]
"""

from __future__ import annotations

from collections.abc import Callable

from primitives.functions import EPS, norm
from primitives.operations import ARRAY_FORMS

globals().update(ARRAY_FORMS)  # vAdd, vSub, vMult, … : every declared function, by name

__all__ = ["EPS", "norm", *ARRAY_FORMS]


def __getattr__(name: str) -> Callable:  # for the type checker: the names set above
    raise AttributeError(f"module primitives.vector has no function {name!r}")
