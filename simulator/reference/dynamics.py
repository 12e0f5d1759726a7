"""docs/model.md §5 step 3 of reference, in numpy (kernels/dynamics.py's oracle): the thesis's ζ.

A non-finite or zero v1 keeps v0. ``eq15``: v2 = ζ(v1) (v1's direction turned toward v0
until within the turn limit, its length clamped into [v_min, v_max], v2 moved toward v0
until 2‖v2 − v0‖ ≤ a_max, its speed re-checked), then v = v0 + min(1, 2·dt)(v2 − v0) with
‖v‖ clamped into [v_min, v_max]; ``eq15-velocity``: v = v2; ``capped-acceleration``:
a = 2 (v1 − v0) scaled down to ‖a‖ ≤ a_max, v = v0 + a·dt, v0 rotated toward v by exactly
the limit where v turns further, ‖v‖ clamped.
"""

from __future__ import annotations

import numpy as np

from simulator.inputs import ZETA_RULES, Motion


def constrain_all(
    vel: np.ndarray, desired: np.ndarray, motion: Motion, out: np.ndarray, live: np.ndarray
) -> None:
    limits = motion._replace(max_speed=row_max_speeds(motion, len(live))[live])
    out[live] = constrain(vel[live], desired[live], limits)


def row_max_speeds(motion: Motion, rows: int) -> np.ndarray:
    """Each row's max speed: its vehicle's by role (motion.speeds), or max_speed for all."""
    if len(motion.speeds) == 0:
        return np.full(rows, motion.max_speed)
    return np.tile(motion.speeds, rows // len(motion.speeds))


def constrain(v0: np.ndarray, v1: np.ndarray, config: Motion) -> np.ndarray:
    """The (n, 3) velocities flown this step; v0 must be non-zero rows (speed ≥ v_min)."""
    with np.errstate(all="ignore"):
        keep = ~(np.isfinite(v1).all(axis=1) & (v1 != 0).any(axis=1))
        desired = np.where(keep[:, None], v0, v1)
        rule = ZETA_RULES[config.zeta]
        if rule == "capped-acceleration":
            return _capped_acceleration(v0, desired, config)
        v2 = zeta(v0, desired, config)
        if rule == "eq15-velocity":
            v = v2
        else:
            v = _clamp_speed(v0 + min(1.0, 2.0 * config.dt) * (v2 - v0), v0, config)
        return np.where(keep[:, None], v0, v)


def zeta(v0: np.ndarray, v1: np.ndarray, config: Motion) -> np.ndarray:
    """Equation 15's v2 for every row (v1 finite; a zero row is v0's)."""
    scale = np.abs(v1).max(axis=1, keepdims=True)  # measured without overflow
    unit = v1 / scale
    size = _row_norm(unit)
    length = np.clip(scale[:, 0] * size, config.min_speed, config.max_speed)
    unit = unit / size[:, None]
    e0 = v0 / _row_norm(v0)[:, None]
    over = np.einsum("ij,ij->i", e0, unit) < config.cos_turn
    if over.any():
        unit[over] = rotate_toward(e0[over], unit[over], config.max_turn)
    v2 = length[:, None] * unit
    change = v2 - v0
    size = _row_norm(change)
    limit = config.max_accel / 2.0
    far = size > limit
    v2[far] = v0[far] + (limit / size[far])[:, None] * change[far]
    return _clamp_speed(v2, v0, config)


def _capped_acceleration(v0: np.ndarray, v1: np.ndarray, config: Motion) -> np.ndarray:
    v = v0 + _capped_accel(v1 - v0, config.max_accel) * config.dt
    v = _limit_turn(v0, v, config.max_turn)
    return _clamp_speed(v, v0, config)


def _row_norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("ij,ij->i", a, a))


def _capped_accel(change: np.ndarray, a_max: float) -> np.ndarray:
    accel = 2.0 * change
    size = _row_norm(accel)
    huge = ~np.isfinite(size)  # finite but enormous v1: measure it without overflow
    if huge.any():
        scale = np.abs(change[huge]).max(axis=1, keepdims=True)
        unit = change[huge] / scale
        accel[huge] = unit / _row_norm(unit)[:, None] * a_max
        size[huge] = a_max
    factor = np.minimum(1.0, a_max / np.where(size > 0, size, 1.0))
    return accel * factor[:, None]


def _limit_turn(v0: np.ndarray, v: np.ndarray, max_turn: float) -> np.ndarray:
    # angle(v0, v) > limit  <=>  cos(angle) < cos(limit), without a cross product or arccos
    cos_limit = np.cos(max_turn) * _row_norm(v0) * _row_norm(v)
    over = np.einsum("ij,ij->i", v0, v) < cos_limit
    if not over.any():
        return v
    out = v.copy()
    out[over] = rotate_toward(v0[over], v[over], max_turn)
    return out


def rotate_toward(v0: np.ndarray, v: np.ndarray, angle: float) -> np.ndarray:
    """v0 turned by exactly ``angle`` toward v, with v's length."""
    e0 = v0 / _row_norm(v0)[:, None]
    perp = v - np.einsum("ij,ij->i", v, e0)[:, None] * e0
    size = _row_norm(perp)
    opposite = size <= 1e-12 * _row_norm(v)  # v against v0: any perpendicular will do
    if opposite.any():
        perp[opposite] = _any_perpendicular(e0[opposite])
        size[opposite] = _row_norm(perp[opposite])
    e1 = perp / size[:, None]
    return _row_norm(v)[:, None] * (np.cos(angle) * e0 + np.sin(angle) * e1)


def _any_perpendicular(e: np.ndarray) -> np.ndarray:
    axis = np.eye(3)[np.argmin(np.abs(e), axis=1)]
    return np.cross(e, axis)


def _clamp_speed(v: np.ndarray, v0: np.ndarray, config: Motion) -> np.ndarray:
    """Each row's length clamped into [v_min, v_max]; v0's row where v's is zero."""
    v = np.where((v == 0).all(axis=1)[:, None], v0, v)  # stopped dead: keep the heading
    speed = _row_norm(v)
    return v * (np.clip(speed, config.min_speed, config.max_speed) / speed)[:, None]
