"""Compiled (numba) kernels for the dense path: one call senses, one call flies a step.

They compute exactly what the numpy modules compute (sensors, dynamics, collisions, fitness;
tests/simulator/test_fast.py checks them step by step against those), vehicle by vehicle
in loops, so a step costs a few microseconds instead of a hundred numpy calls. The numpy
modules stay the reference and serve the large swarms (k-d tree) and the fallback when
numba is missing.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Rows of the sense table filled by sense_all, in this order.
SENSE_ROWS = (
    "getAvgVelocity",
    "getCenterNeighbors",
    "myClosestNeighbor",
    "getAwayVector",
    "getCloserVector",
    "getAvgHeading",
    "avoidVector",
    "centerVector",
    "getClosestObstacle",
    "getTargetPosition",
)


# Kernels index scalars (pos[k, i, c]) and loop inside one call per step (or per trial):
# numba passes every array argument of a call as a reference-counted struct, so a helper
# called per vehicle or per pair with arrays costs more than its arithmetic.


@njit(cache=True)
def sense_all(pos, vel, alive, reached, targets, radii, wants, solids, out):
    """out[s, k, i] for each sense s of SENSE_ROWS with wants[s] (out zeroed by the caller);
    radii = (sensor, r_crowded, r_isolated, d_min, d_comfort). Dead vehicles see nobody,
    and nobody sees them. Each pair is measured once and counted for both vehicles.
    solids = (box_min, box_max, sph_c, sph_r)."""
    n_trials, n = alive.shape
    if wants[8]:
        _obstacle_offsets(pos, radii[0], solids[0], solids[1], solids[2], solids[3], out)
    if wants[9]:
        _target_offsets(pos, reached, targets, out)
    r2 = radii**2
    for k in range(n_trials):
        counts = np.zeros((n, 5))  # all, away, closer, avoid, center
        sums = np.zeros((n, 7, 3))  # position, velocity, heading, away, closer, avoid, center
        best = np.full(n, np.inf)
        nearest = np.full(n, -1)
        for i in range(n):
            if not alive[k, i]:
                continue
            for j in range(i + 1, n):
                if not alive[k, j]:
                    continue
                dx = pos[k, j, 0] - pos[k, i, 0]
                dy = pos[k, j, 1] - pos[k, i, 1]
                dz = pos[k, j, 2] - pos[k, i, 2]
                d2 = dx * dx + dy * dy + dz * dz
                if d2 > r2[0]:
                    continue
                for side in range(2):
                    me, other = (i, j) if side == 0 else (j, i)
                    if d2 < best[me]:  # candidates come in index order: lowest index wins ties
                        best[me] = d2
                        nearest[me] = other
                    counts[me, 0] += 1
                    for c in range(3):
                        sums[me, 0, c] += pos[k, other, c]
                        sums[me, 1, c] += vel[k, other, c]
                    if wants[5]:
                        v = vel[k, other]
                        speed = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                        for c in range(3):
                            sums[me, 2, c] += vel[k, other, c] / speed
                    # away: < r_crowded, closer: > r_isolated, avoid: < d_min, center: > d_comfort
                    for subset, inside in enumerate(
                        (d2 < r2[1], d2 > r2[2], d2 < r2[3], d2 > r2[4])
                    ):
                        if inside:
                            counts[me, 1 + subset] += 1
                            for c in range(3):
                                sums[me, 3 + subset, c] += pos[k, other, c]
        _finish(pos, k, counts, sums, nearest, out)


@njit(cache=True)
def _target_offsets(pos, reached, targets, out):
    last = targets.shape[0] - 1
    for k in range(pos.shape[0]):
        for i in range(pos.shape[1]):
            g = min(reached[k, i], last)
            for c in range(3):
                out[9, k, i, c] = targets[g, c] - pos[k, i, c]


@njit(cache=True)
def _finish(pos, k, counts, sums, nearest, out):
    rows = (3, 4, 6, 7)  # away, closer, avoid, center
    signs = (-1.0, 1.0, -1.0, 1.0)  # away and avoid point from the others
    for i in range(counts.shape[0]):
        count = counts[i, 0]
        if count == 0:
            continue
        for c in range(3):
            out[0, k, i, c] = sums[i, 1, c] / count
            out[1, k, i, c] = sums[i, 0, c] / count - pos[k, i, c]
            out[2, k, i, c] = pos[k, nearest[i], c] - pos[k, i, c]
            out[5, k, i, c] = sums[i, 2, c] / count
        for s in range(4):
            if counts[i, 1 + s] > 0:
                for c in range(3):
                    mean = sums[i, 3 + s, c] / counts[i, 1 + s]
                    out[rows[s], k, i, c] = signs[s] * (mean - pos[k, i, c])


@njit(cache=True)
def nearest_solid(points, box_min, box_max, sph_c, sph_r, near, dist):
    """For each row of points: the nearest point of any solid and its distance (ties: the
    first solid, the ground), as geometry.closest_static."""
    for m in range(points.shape[0]):
        x, y, z = points[m, 0], points[m, 1], points[m, 2]
        best = np.inf
        for b in range(box_min.shape[0]):
            qx = min(max(x, box_min[b, 0]), box_max[b, 0])
            qy = min(max(y, box_min[b, 1]), box_max[b, 1])
            qz = min(max(z, box_min[b, 2]), box_max[b, 2])
            d = math.sqrt((x - qx) ** 2 + (y - qy) ** 2 + (z - qz) ** 2)
            if d < best:
                best, near[m, 0], near[m, 1], near[m, 2] = d, qx, qy, qz
        for s in range(sph_c.shape[0]):
            ox, oy, oz = x - sph_c[s, 0], y - sph_c[s, 1], z - sph_c[s, 2]
            r = math.sqrt(ox * ox + oy * oy + oz * oz)
            f = 0.0 if r <= sph_r[s] else sph_r[s] / r
            qx, qy, qz = (
                (x, y, z)
                if r <= sph_r[s]
                else (sph_c[s, 0] + f * ox, sph_c[s, 1] + f * oy, sph_c[s, 2] + f * oz)
            )
            d = math.sqrt((x - qx) ** 2 + (y - qy) ** 2 + (z - qz) ** 2)
            if d < best:
                best, near[m, 0], near[m, 1], near[m, 2] = d, qx, qy, qz
        dist[m] = best


@njit(cache=True)
def _obstacle_offsets(pos, radius, box_min, box_max, sph_c, sph_r, out):
    flat = pos.reshape(-1, 3)
    near, dist = np.empty_like(flat), np.empty(flat.shape[0])
    nearest_solid(flat, box_min, box_max, sph_c, sph_r, near, dist)
    table = out[8].reshape(-1, 3)
    for m in range(flat.shape[0]):
        if dist[m] <= radius:
            for c in range(3):
                table[m, c] = near[m, c] - flat[m, c]


@njit(cache=True)
def swept_distance(p0, delta, box_min, box_max, sph_c, sph_r):
    """Least distance from the segment p0 → p0 + delta to any solid (as geometry.py)."""
    best = np.inf
    for b in range(box_min.shape[0]):
        best = min(best, _segment_box(p0, delta, box_min[b], box_max[b]))
    for s in range(sph_c.shape[0]):
        length2 = (delta**2).sum()
        t = 0.0 if length2 == 0 else ((sph_c[s] - p0) * delta).sum() / length2
        t = min(max(t, 0.0), 1.0)
        gap = math.sqrt(((p0 + t * delta - sph_c[s]) ** 2).sum()) - sph_r[s]
        best = min(best, max(gap, 0.0))
    return best


@njit(cache=True)
def _segment_box(p0, delta, lo, hi):
    """Piecewise-quadratic minimum, as geometry.segment_box_distance (rarely called)."""
    breaks = np.empty(8)
    breaks[0], breaks[7] = 0.0, 1.0
    for c in range(3):
        for m in range(2):
            bound = lo[c] if m == 0 else hi[c]
            t = (bound - p0[c]) / delta[c] if delta[c] != 0 else 1.0
            breaks[1 + 2 * c + m] = min(max(t, 0.0), 1.0) if math.isfinite(t) else 1.0
    breaks.sort()
    best = np.inf
    alpha, beta = np.zeros(3), np.zeros(3)
    for piece in range(7):
        start, end = breaks[piece], breaks[piece + 1]
        for c in range(3):
            mid = p0[c] + (start + end) / 2 * delta[c]
            outside = mid < lo[c] or mid > hi[c]
            alpha[c] = p0[c] - (lo[c] if mid < lo[c] else hi[c]) if outside else 0.0
            beta[c] = delta[c] if outside else 0.0
        bb, ab = (beta * beta).sum(), (alpha * beta).sum()
        t = min(max(-ab / bb if bb > 0 else start, start), end)
        best = min(best, ((alpha + beta * t) ** 2).sum())
    return math.sqrt(best)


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
