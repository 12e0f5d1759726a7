"""Gaussian sensor and actuator noise (docs/model.md §5), drawn from each trial's own stream.

A trial's stream is a counter-based generator: one 64-bit key drawn from the trial's seeded
generator when its flight starts, and each number a hash (splitmix64) of the key and of
where it is used — the step, the vehicle, the channel (which sense, or the actuator) and
the component. So every number is fixed by the trial's seed alone, whichever order or path
(compiled or step by step) asks for it, and a trial in a batch draws what it draws alone.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.kernels.types import Array

ACTUATOR = 12  # channels 0 … 9: the sense table's rows 0 … 9, 10 velocity, 11 position
VELOCITY, POSITION = 10, 11
# each sense row's channel: rows 0 … 9 their own, row 10 (getClosestOtherRole) 15, row
# 11 (getNearestUnseen) 16 and row 12 (getClosestEnemy) 17, after the actuator's and the
# gusts' (13, 14), so that every channel stays what it was
SENSE_CHANNELS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 15, 16, 17)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_PRIMES = (np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB),
           np.uint64(0xD6E8FEB86659FD93), np.uint64(0xA0761D6478BD642F))  # fmt: skip
_UNIT = 1.0 / 9007199254740992.0  # 2^-53


@njit(inline="always")
def _mix(z: np.uint64) -> np.uint64:
    z = (z ^ (z >> np.uint64(30))) * _PRIMES[0]
    z = (z ^ (z >> np.uint64(27))) * _PRIMES[1]
    return z ^ (z >> np.uint64(31))


@njit(cache=True)
def normal(key: int, step: int, vehicle: int, channel: int, component: int) -> float:
    """A standard normal number, the same for the same arguments (Box–Muller)."""
    x = np.uint64(key) + np.uint64(step) * _GOLDEN
    x = _mix(x ^ (np.uint64(vehicle) * _PRIMES[2]))
    x = _mix(x ^ (np.uint64(channel * 3 + component) * _PRIMES[3]))
    u1 = float(x >> np.uint64(11)) * _UNIT
    u2 = float(_mix(x + _GOLDEN) >> np.uint64(11)) * _UNIT
    return math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)


@njit(cache=True)
def perturb(
    rows: Array, keys: Array, n: int, step: int, channel: int, sigma: float, relative: bool
) -> None:
    """Add noise to each row of ``rows`` (K·n, 3) in place: N(0, σ²) per component, or
    N(0, (σ‖row‖)²) when ``relative``; row m is vehicle m % n of trial m // n."""
    for m in range(rows.shape[0]):
        scale = sigma
        if relative:
            scale *= math.sqrt(rows[m, 0] ** 2 + rows[m, 1] ** 2 + rows[m, 2] ** 2)
        for c in range(3):
            rows[m, c] += scale * normal(keys[m // n], step, m % n, channel, c)


@njit(cache=True)
def clamp_speeds(vel: Array, v_min: float, v_max: float, speeds: Array) -> None:
    """Each row's length back into [v_min, v_max] (after the actuator's noise); v_max its
    vehicle's in ``speeds`` where that is not empty (inputs.Motion.speeds)."""
    n = speeds.shape[0]
    for m in range(vel.shape[0]):
        speed = math.sqrt(vel[m, 0] ** 2 + vel[m, 1] ** 2 + vel[m, 2] ** 2)
        if speed > 0:
            f = min(max(speed, v_min), speeds[m % n] if n else v_max) / speed
            for c in range(3):
                vel[m, c] *= f
