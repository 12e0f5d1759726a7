"""The checks a map file's fields share (simulator.maps, simulator.missions)."""

from __future__ import annotations

import math

import numpy as np

from simulator.errors import SimulationError

MAX_COORDINATE = 1e9  # beyond this a position's rounding (1e-7 at 1e9) swamps the contact tests


def checked_vector(value: object, where: str) -> np.ndarray:
    if not (isinstance(value, list) and len(value) == 3 and all(map(finite_number, value))):
        raise SimulationError(f"{where}: expected a list of 3 numbers, got {value!r}")
    if max(abs(x) for x in value) > MAX_COORDINATE:
        raise SimulationError(
            f"{where}: expected coordinates within ±{MAX_COORDINATE:g} (a position's rounding "
            f"grows with its size), got {value!r}"
        )
    return np.array(value, dtype=float)


def finite_number(x: object) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
