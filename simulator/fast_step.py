"""Compiled (numba) flight of one step for the dense path: SPEC §5 steps 3–7.

Constrain, move, collide, reach targets and accumulate the objectives for a whole batch in
one call, as trial.Flight does with simulator.dynamics, collisions and fitness
(tests/simulator/test_fast.py checks them step by step).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.fast_geometry import nearest_solid, swept_distance


@njit(cache=True)
def constrain_one(v0x, v0y, v0z, v1x, v1y, v1z, dt, a_max, max_turn, v_min, v_max):
    """SPEC §5 step 3 for one vehicle (dynamics.constrain, row by row), as a 3-tuple."""
    bad = not (math.isfinite(v1x) and math.isfinite(v1y) and math.isfinite(v1z))
    bad = bad or (v1x == 0 and v1y == 0 and v1z == 0)
    cx, cy, cz = (0.0, 0.0, 0.0) if bad else (v1x - v0x, v1y - v0y, v1z - v0z)
    ax, ay, az = 2.0 * cx, 2.0 * cy, 2.0 * cz
    size = math.sqrt(ax * ax + ay * ay + az * az)
    if not math.isfinite(size):  # enormous v1: measure it without overflow
        scale = max(abs(cx), abs(cy), abs(cz))
        ux, uy, uz = cx / scale, cy / scale, cz / scale
        un = math.sqrt(ux * ux + uy * uy + uz * uz)
        ax, ay, az = ux / un * a_max, uy / un * a_max, uz / un * a_max
        size = a_max
    f = min(1.0, a_max / (size if size > 0 else 1.0))
    vx, vy, vz = v0x + ax * f * dt, v0y + ay * f * dt, v0z + az * f * dt
    n0 = math.sqrt(v0x * v0x + v0y * v0y + v0z * v0z)
    nv = math.sqrt(vx * vx + vy * vy + vz * vz)
    if v0x * vx + v0y * vy + v0z * vz < math.cos(max_turn) * n0 * nv:
        vx, vy, vz = _rotate_toward(v0x / n0, v0y / n0, v0z / n0, vx, vy, vz, nv, max_turn)
    if vx == 0 and vy == 0 and vz == 0:
        vx, vy, vz = v0x, v0y, v0z
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    g = min(max(speed, v_min), v_max) / speed
    return vx * g, vy * g, vz * g


@njit(cache=True)
def _rotate_toward(ex, ey, ez, vx, vy, vz, nv, angle):
    along = vx * ex + vy * ey + vz * ez
    px, py, pz = vx - along * ex, vy - along * ey, vz - along * ez
    size = math.sqrt(px * px + py * py + pz * pz)
    if size <= 1e-12 * nv:  # v against v0: any perpendicular will do
        a = 0 if abs(ex) <= min(abs(ey), abs(ez)) else (1 if abs(ey) <= abs(ez) else 2)
        kx, ky, kz = (1.0 if a == 0 else 0.0), (1.0 if a == 1 else 0.0), (1.0 if a == 2 else 0.0)
        px, py, pz = ey * kz - ez * ky, ez * kx - ex * kz, ex * ky - ey * kx
        size = math.sqrt(px * px + py * py + pz * pz)
    c, s = math.cos(angle), math.sin(angle)
    return (
        nv * (c * ex + s * px / size),
        nv * (c * ey + s * py / size),
        nv * (c * ez + s * pz / size),
    )


@njit(cache=True)
def fly_step(state, desired, static_dist, world, params, time, tally):
    """Constrain, move, collide, reach targets and accumulate, as trial.Flight does.

    state = (pos, vel, alive, reached); world = (targets, box_min, box_max, sph_c, sph_r);
    params = (dt, a_max, max_turn, v_min, v_max, rho, reach, target_radius, weight);
    tally = (center, target, crash_time). Updates all of them in place."""
    pos, vel, alive, reached = state
    new_pos, new_vel = np.empty_like(pos), np.empty_like(vel)
    _constrain_all(pos, vel, desired, params, new_pos, new_vel)
    crashed = _static_hits(pos, new_pos, alive, static_dist, world, params[5])
    for k in range(alive.shape[0]):
        _pair_crashes(pos, new_vel, alive, k, params, crashed)
    _settle(pos, vel, alive, new_pos, new_vel, crashed, time, tally[2])
    _reach_targets(pos, alive, reached, world[0], params[7])
    _accumulate(pos, alive, reached, world[0], params[8], tally[0], tally[1])
    return crashed


@njit(cache=True)
def _constrain_all(pos, vel, desired, params, new_pos, new_vel):
    dt, a_max, max_turn, v_min, v_max = params[0], params[1], params[2], params[3], params[4]
    flat_v, flat_p = vel.reshape(-1, 3), pos.reshape(-1, 3)
    out_v, out_p = new_vel.reshape(-1, 3), new_pos.reshape(-1, 3)
    for m in range(flat_v.shape[0]):
        v = constrain_one(
            flat_v[m, 0], flat_v[m, 1], flat_v[m, 2],
            desired[m, 0], desired[m, 1], desired[m, 2],
            dt, a_max, max_turn, v_min, v_max,
        )  # fmt: skip
        for c in range(3):
            out_v[m, c] = v[c]
            out_p[m, c] = flat_p[m, c] + v[c] * dt


@njit(cache=True)
def _static_hits(pos, new_pos, alive, static_dist, world, rho):
    """collisions.static_hits: p1 within ρ of a solid, or the exact swept test when the
    start was near enough (d0 − length ≤ ρ) for the segment to come within ρ."""
    _, box_min, box_max, sph_c, sph_r = world
    p0s, p1s, live = pos.reshape(-1, 3), new_pos.reshape(-1, 3), alive.reshape(-1)
    near, d1 = np.empty_like(p1s), np.empty(p1s.shape[0])
    nearest_solid(p1s, box_min, box_max, sph_c, sph_r, near, d1)
    hits = np.zeros(alive.shape, np.bool_)
    flat_hits = hits.reshape(-1)
    for m in range(p1s.shape[0]):
        d0, static_dist[m] = static_dist[m], d1[m]
        if d1[m] <= rho:
            flat_hits[m] = True
            continue
        length = math.sqrt(((p1s[m] - p0s[m]) ** 2).sum()) if live[m] else 0.0
        if live[m] and d0 - length <= rho:
            delta = p1s[m] - p0s[m]
            flat_hits[m] = swept_distance(p0s[m], delta, box_min, box_max, sph_c, sph_r) <= rho
    return hits


@njit(cache=True)
def _pair_crashes(pos, vel, alive, k, params, crashed):
    dt, contact, reach = params[0], 2 * params[5], params[6]
    n = alive.shape[1]
    for i in range(n):
        if not alive[k, i]:
            continue
        for j in range(i + 1, n):
            if not alive[k, j]:
                continue
            ox = pos[k, j, 0] - pos[k, i, 0]
            oy = pos[k, j, 1] - pos[k, i, 1]
            oz = pos[k, j, 2] - pos[k, i, 2]
            if ox * ox + oy * oy + oz * oz > reach * reach:
                continue
            rx = vel[k, j, 0] - vel[k, i, 0]
            ry = vel[k, j, 1] - vel[k, i, 1]
            rz = vel[k, j, 2] - vel[k, i, 2]
            vv, ov = rx * rx + ry * ry + rz * rz, ox * rx + oy * ry + oz * rz
            t = min(max(-ov / vv if vv > 0 else 0.0, 0.0), dt)
            gx, gy, gz = ox + rx * t, oy + ry * t, oz + rz * t
            if gx * gx + gy * gy + gz * gz <= contact * contact:
                crashed[k, i] = True
                crashed[k, j] = True


@njit(cache=True)
def _settle(pos, vel, alive, new_pos, new_vel, crashed, time, crash_time):
    for k in range(alive.shape[0]):
        for i in range(alive.shape[1]):
            if not alive[k, i]:
                crashed[k, i] = False
            elif crashed[k, i]:
                alive[k, i] = False
                crash_time[k, i] = time
            else:
                for c in range(3):
                    pos[k, i, c] = new_pos[k, i, c]
                    vel[k, i, c] = new_vel[k, i, c]


@njit(cache=True)
def _reach_targets(pos, alive, reached, targets, radius):
    last = targets.shape[0] - 1
    for k in range(alive.shape[0]):
        for i in range(alive.shape[1]):
            g = reached[k, i]
            if alive[k, i] and g <= last:
                d2 = 0.0
                for c in range(3):
                    d2 += (pos[k, i, c] - targets[g, c]) ** 2
                if d2 <= radius * radius:
                    reached[k, i] += 1


@njit(cache=True)
def _accumulate(pos, alive, reached, targets, weight, center, target):
    last = targets.shape[0] - 1
    for k in range(alive.shape[0]):
        count = alive[k].sum()
        if count == 0:
            continue
        share = 1.0 / count
        cx, cy, cz = 0.0, 0.0, 0.0
        for i in range(alive.shape[1]):
            if alive[k, i]:
                cx += share * pos[k, i, 0]
                cy += share * pos[k, i, 1]
                cz += share * pos[k, i, 2]
        c_sum, d_sum = 0.0, 0.0
        for i in range(alive.shape[1]):
            if alive[k, i]:
                x, y, z = pos[k, i, 0], pos[k, i, 1], pos[k, i, 2]
                g = min(reached[k, i], last)
                c_sum += share * math.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2)
                tx, ty, tz = targets[g, 0], targets[g, 1], targets[g, 2]
                d_sum += share * math.sqrt((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
        center[k] += weight * c_sum
        target[k] += weight * d_sum
