"""Compiled docs/model.md §5 step 3, the thesis's ζ: from desired velocity v1 to the velocity flown.

a = 2 (v1 − v0), scaled down to ‖a‖ ≤ a_max; v = v0 + a·dt; if the angle between v0 and v
exceeds the turn limit, v0 is rotated toward v by exactly the limit, keeping ‖v‖; ‖v‖ is
clamped into [v_min, v_max]. A non-finite or zero v1 keeps v0 (step 2).
reference/dynamics.py is the same rule in numpy.
"""

from __future__ import annotations

import math

from numba import njit

from simulator.inputs import Motion
from simulator.kernels.types import Array, Vec3


@njit(cache=True, inline="always")
def constrain_all(vel: Array, desired: Array, motion: Motion, out: Array, live: Array) -> None:
    """out[m] = the velocity flown by row m where ``live`` (vel and desired are (rows, 3));
    other rows of out are left as they were."""
    for m in range(vel.shape[0]):
        if not live[m]:
            continue
        v = constrain_one(
            vel[m, 0], vel[m, 1], vel[m, 2], desired[m, 0], desired[m, 1], desired[m, 2], motion
        )
        out[m, 0], out[m, 1], out[m, 2] = v


@njit(cache=True)
def constrain_one(
    v0x: float, v0y: float, v0z: float, v1x: float, v1y: float, v1z: float, motion: Motion
) -> Vec3:
    """One vehicle's constrained velocity, as a 3-tuple."""
    bad = not (math.isfinite(v1x) and math.isfinite(v1y) and math.isfinite(v1z))
    bad = bad or (v1x == 0 and v1y == 0 and v1z == 0)
    cx, cy, cz = (0.0, 0.0, 0.0) if bad else (v1x - v0x, v1y - v0y, v1z - v0z)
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
    if vx == 0 and vy == 0 and vz == 0:
        vx, vy, vz = v0x, v0y, v0z
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    g = min(max(speed, motion.min_speed), motion.max_speed) / speed
    return vx * g, vy * g, vz * g


@njit(cache=True)
def _rotate_toward(
    ex: float, ey: float, ez: float, vx: float, vy: float, vz: float, nv: float, motion: Motion
) -> Vec3:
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
