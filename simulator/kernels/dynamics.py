"""Compiled docs/model.md §5 step 3, the thesis's ζ: from desired velocity v1 to the velocity flown.

A non-finite or zero v1 keeps v0 (step 2). Then, by ``motion.zeta`` (inputs.ZETA_RULES):

- ``eq15`` (equation 15 as printed): v2 = ζ(v1) — v1's direction turned toward v0 until
  within the turn limit, its length clamped into [v_min, v_max], then v2 moved toward v0
  until 2‖v2 − v0‖ ≤ a_max, and its speed re-checked (a point between two velocities can be
  slower than both) — then a = 2 (v2 − v0) is applied over the step: v = v0 + a·dt (at most
  v2 itself), ‖v‖ clamped into [v_min, v_max];
- ``eq15-velocity``: v = v2 at once (Breve's set-velocity);
- ``capped-acceleration``: a = 2 (v1 − v0), scaled down to ‖a‖ ≤ a_max; v = v0 + a·dt; if
  v turns away from v0 by more than the limit, v0 is rotated toward v by exactly the limit,
  keeping ‖v‖; ‖v‖ clamped into [v_min, v_max].

reference/dynamics.py is the same rule in numpy.
"""

from __future__ import annotations

import math

from numba import njit

from simulator.inputs import ZETA_RULES, Motion
from simulator.kernels.types import Array, Vec3

EQ15_VELOCITY = ZETA_RULES.index("eq15-velocity")  # motion.zeta's values
CAPPED_ACCELERATION = ZETA_RULES.index("capped-acceleration")


@njit(cache=True, inline="always")
def constrain_all(vel: Array, desired: Array, motion: Motion, out: Array, live: Array) -> None:
    """out[m] = the velocity flown by row m where ``live`` (vel and desired are (rows, 3));
    other rows of out are left as they were."""
    speeds = motion.speeds  # each vehicle's max speed where the roles' differ
    kinds = speeds.shape[0]
    for m in range(vel.shape[0]):
        if not live[m]:
            continue
        v_max = speeds[m % kinds] if kinds else motion.max_speed
        v0 = (vel[m, 0], vel[m, 1], vel[m, 2])
        v = constrain_one(v0, (desired[m, 0], desired[m, 1], desired[m, 2]), motion, v_max)
        out[m, 0], out[m, 1], out[m, 2] = v


@njit(cache=True)
def constrain_one(v0: Vec3, v1: Vec3, motion: Motion, v_max: float) -> Vec3:
    """One vehicle's velocity flown, as a 3-tuple; ``v_max`` its maximum speed (its role's:
    a scalar, so that no tuple holding an array is rebuilt per row)."""
    bad = not (math.isfinite(v1[0]) and math.isfinite(v1[1]) and math.isfinite(v1[2]))
    bad = bad or (v1[0] == 0 and v1[1] == 0 and v1[2] == 0)
    if motion.zeta == CAPPED_ACCELERATION:
        return _capped_acceleration(v0, v0 if bad else v1, motion, v_max)
    if bad:
        return v0
    v2 = zeta(v0, v1, motion, v_max)
    if motion.zeta == EQ15_VELOCITY:
        return v2
    f = min(1.0, 2.0 * motion.dt)  # a = 2 (v2 − v0) over dt, never past v2
    v = (v0[0] + f * (v2[0] - v0[0]), v0[1] + f * (v2[1] - v0[1]), v0[2] + f * (v2[2] - v0[2]))
    return _clamp_speed(v, v0, motion, v_max)


@njit(cache=True)
def zeta(v0: Vec3, v1: Vec3, motion: Motion, v_max: float) -> Vec3:
    """Equation 15: v2 within the turn limit of v0, v_min ≤ ‖v2‖ ≤ v_max and
    2‖v2 − v0‖ ≤ a_max (v1 finite and non-zero)."""
    scale = max(abs(v1[0]), abs(v1[1]), abs(v1[2]))  # measured without overflow
    ux, uy, uz = v1[0] / scale, v1[1] / scale, v1[2] / scale
    un = math.sqrt(ux * ux + uy * uy + uz * uz)
    length = min(max(scale * un, motion.min_speed), v_max)
    ux, uy, uz = ux / un, uy / un, uz / un
    n0 = math.sqrt(v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2])
    ex, ey, ez = v0[0] / n0, v0[1] / n0, v0[2] / n0
    if ex * ux + ey * uy + ez * uz < motion.cos_turn:
        ux, uy, uz = _rotate_toward(ex, ey, ez, ux, uy, uz, 1.0, motion)
    vx, vy, vz = length * ux, length * uy, length * uz
    cx, cy, cz = vx - v0[0], vy - v0[1], vz - v0[2]
    change = math.sqrt(cx * cx + cy * cy + cz * cz)
    limit = motion.max_accel / 2.0
    if change > limit:
        f = limit / change
        vx, vy, vz = v0[0] + f * cx, v0[1] + f * cy, v0[2] + f * cz
    return _clamp_speed((vx, vy, vz), v0, motion, v_max)


@njit(cache=True, inline="always")
def _clamp_speed(v: Vec3, v0: Vec3, motion: Motion, v_max: float) -> Vec3:
    """v with its length clamped into [v_min, v_max]; v0 where v is zero."""
    vx, vy, vz = v
    if vx == 0 and vy == 0 and vz == 0:
        vx, vy, vz = v0
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    g = min(max(speed, motion.min_speed), v_max) / speed
    return vx * g, vy * g, vz * g


@njit(cache=True)
def _capped_acceleration(v0: Vec3, v1: Vec3, motion: Motion, v_max: float) -> Vec3:
    v0x, v0y, v0z = v0
    cx, cy, cz = v1[0] - v0x, v1[1] - v0y, v1[2] - v0z
    ax, ay, az = 2.0 * cx, 2.0 * cy, 2.0 * cz
    a_max = motion.max_accel
    size = math.sqrt(ax * ax + ay * ay + az * az)
    if not math.isfinite(size):  # enormous v1: measure it without overflow
        scale = max(abs(cx), abs(cy), abs(cz))
        ux, uy, uz = cx / scale, cy / scale, cz / scale
        un = math.sqrt(ux * ux + uy * uy + uz * uz)
        ax, ay, az = ux / un * a_max, uy / un * a_max, uz / un * a_max
        size = a_max
    f = min(1.0, a_max / (size if size > 0 else 1.0))
    dt = motion.dt
    vx, vy, vz = v0x + ax * f * dt, v0y + ay * f * dt, v0z + az * f * dt
    n0 = math.sqrt(v0x * v0x + v0y * v0y + v0z * v0z)
    nv = math.sqrt(vx * vx + vy * vy + vz * vz)
    if v0x * vx + v0y * vy + v0z * vz < motion.cos_turn * n0 * nv:
        vx, vy, vz = _rotate_toward(v0x / n0, v0y / n0, v0z / n0, vx, vy, vz, nv, motion)
    return _clamp_speed((vx, vy, vz), v0, motion, v_max)


@njit(cache=True)
def _rotate_toward(
    ex: float, ey: float, ez: float, vx: float, vy: float, vz: float, nv: float, motion: Motion
) -> Vec3:
    """The unit vector e turned by exactly the turn limit toward v, times nv."""
    along = vx * ex + vy * ey + vz * ez
    px, py, pz = vx - along * ex, vy - along * ey, vz - along * ez
    size = math.sqrt(px * px + py * py + pz * pz)
    if size <= 1e-12 * nv:  # v against v0: any perpendicular will do
        a = 0 if abs(ex) <= min(abs(ey), abs(ez)) else (1 if abs(ey) <= abs(ez) else 2)
        kx, ky, kz = (1.0 if a == 0 else 0.0), (1.0 if a == 1 else 0.0), (1.0 if a == 2 else 0.0)
        px, py, pz = ey * kz - ez * ky, ez * kx - ex * kz, ex * ky - ey * kx
        size = math.sqrt(px * px + py * py + pz * pz)
    c, s = motion.cos_turn, motion.sin_turn
    return (
        nv * (c * ex + s * px / size),
        nv * (c * ey + s * py / size),
        nv * (c * ez + s * pz / size),
    )
