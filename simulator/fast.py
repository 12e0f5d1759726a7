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
)


# Kernels index scalars (pos[k, i, c]) and never make small arrays or views in the loops:
# an allocation or a view's reference count per vehicle per step costs more than the maths.


@njit(cache=True)
def sense_all(pos, vel, alive, radii, box_min, box_max, sph_c, sph_r, out):
    """out[s, k, i] for each sense s of SENSE_ROWS (out zeroed by the caller); radii =
    (sensor, r_crowded, r_isolated, d_min, d_comfort). Dead vehicles see nobody, and nobody
    sees them."""
    n_trials, n = alive.shape
    sums = np.zeros((7, 3))  # position, velocity, heading, away, closer, avoid, center
    counts = np.zeros(4)
    for k in range(n_trials):
        for i in range(n):
            _obstacle(pos, k, i, radii[0], box_min, box_max, sph_c, sph_r, out)
            if alive[k, i]:
                _neighbourhood(pos, vel, alive, k, i, radii, sums, counts, out)


@njit(cache=True)
def _neighbourhood(pos, vel, alive, k, i, radii, sums, counts, out):
    sums[:] = 0.0
    counts[:] = 0.0
    r2 = radii[0] ** 2
    count, best, nearest = 0, np.inf, -1
    for j in range(alive.shape[1]):
        if j == i or not alive[k, j]:
            continue
        dx, dy, dz = (
            pos[k, j, 0] - pos[k, i, 0],
            pos[k, j, 1] - pos[k, i, 1],
            pos[k, j, 2] - pos[k, i, 2],
        )
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > r2:
            continue
        count += 1
        if d2 < best:
            best, nearest = d2, j
        speed = math.sqrt(vel[k, j, 0] ** 2 + vel[k, j, 1] ** 2 + vel[k, j, 2] ** 2)
        for c in range(3):
            sums[0, c] += pos[k, j, c]
            sums[1, c] += vel[k, j, c]
            sums[2, c] += vel[k, j, c] / speed
        # subsets: away (< r_crowded), closer (> r_isolated), avoid (< d_min), center (> d_comfort)
        inside = (d2 < radii[1] ** 2, d2 > radii[2] ** 2, d2 < radii[3] ** 2, d2 > radii[4] ** 2)
        for s in range(4):
            if inside[s]:
                counts[s] += 1
                for c in range(3):
                    sums[3 + s, c] += pos[k, j, c]
    if count == 0:
        return
    for c in range(3):
        out[0, k, i, c] = sums[1, c] / count
        out[1, k, i, c] = sums[0, c] / count - pos[k, i, c]
        out[2, k, i, c] = pos[k, nearest, c] - pos[k, i, c]
        out[5, k, i, c] = sums[2, c] / count
    for s, row, sign in ((0, 3, -1.0), (1, 4, 1.0), (2, 6, -1.0), (3, 7, 1.0)):
        if counts[s] > 0:
            for c in range(3):
                out[row, k, i, c] = sign * (sums[3 + s, c] / counts[s] - pos[k, i, c])


@njit(cache=True)
def _box_point(x, y, z, lo, hi, b):
    return (
        min(max(x, lo[b, 0]), hi[b, 0]),
        min(max(y, lo[b, 1]), hi[b, 1]),
        min(max(z, lo[b, 2]), hi[b, 2]),
    )


@njit(cache=True)
def _sphere_point(x, y, z, centre, radius, s):
    ox, oy, oz = x - centre[s, 0], y - centre[s, 1], z - centre[s, 2]
    dist = math.sqrt(ox * ox + oy * oy + oz * oz)
    if dist <= radius[s]:
        return (x, y, z)
    f = radius[s] / dist
    return (centre[s, 0] + f * ox, centre[s, 1] + f * oy, centre[s, 2] + f * oz)


@njit(cache=True)
def _gap(x, y, z, q):
    return math.sqrt((x - q[0]) ** 2 + (y - q[1]) ** 2 + (z - q[2]) ** 2)


@njit(cache=True)
def _nearest_solid_point(x, y, z, box_min, box_max, sph_c, sph_r):
    """The nearest point of any solid and its distance (ties: the first solid)."""
    best_q = _box_point(x, y, z, box_min, box_max, 0)
    best = _gap(x, y, z, best_q)
    for b in range(1, box_min.shape[0]):
        q = _box_point(x, y, z, box_min, box_max, b)
        d = _gap(x, y, z, q)
        if d < best:
            best, best_q = d, q
    for s in range(sph_c.shape[0]):
        q = _sphere_point(x, y, z, sph_c, sph_r, s)
        d = _gap(x, y, z, q)
        if d < best:
            best, best_q = d, q
    return best_q, best


@njit(cache=True)
def _obstacle(pos, k, i, radius, box_min, box_max, sph_c, sph_r, out):
    x, y, z = pos[k, i, 0], pos[k, i, 1], pos[k, i, 2]
    q, dist = _nearest_solid_point(x, y, z, box_min, box_max, sph_c, sph_r)
    if dist <= radius:
        out[8, k, i, 0], out[8, k, i, 1], out[8, k, i, 2] = q[0] - x, q[1] - y, q[2] - z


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
def constrain_one(v0x, v0y, v0z, v1x, v1y, v1z, params):
    """SPEC §5 step 3 for one vehicle (dynamics.constrain, row by row), as a 3-tuple;
    params = (dt, a_max, max_turn, v_min, v_max, ...)."""
    dt, a_max, max_turn, v_min, v_max = params[0], params[1], params[2], params[3], params[4]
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
    n_trials, n = alive.shape
    new_pos, new_vel = np.empty_like(pos), np.empty_like(vel)
    crashed = np.zeros(alive.shape, np.bool_)
    for k in range(n_trials):
        for i in range(n):
            row = k * n + i
            v = constrain_one(
                vel[k, i, 0], vel[k, i, 1], vel[k, i, 2],
                desired[row, 0], desired[row, 1], desired[row, 2], params,
            )  # fmt: skip
            for c in range(3):
                new_vel[k, i, c] = v[c]
                new_pos[k, i, c] = pos[k, i, c] + v[c] * params[0]
            crashed[k, i] = _hits_solid(pos, new_pos, k, i, row, static_dist, alive, world, params)
        _pair_crashes(pos, new_vel, alive, k, params, crashed)
    _settle(pos, vel, alive, new_pos, new_vel, crashed, time, tally[2])
    _reach_targets(pos, alive, reached, world[0], params[7])
    _accumulate(pos, alive, reached, world[0], params[8], tally[0], tally[1])
    return crashed


@njit(cache=True)
def _hits_solid(pos, new_pos, k, i, row, static_dist, alive, world, params):
    _, box_min, box_max, sph_c, sph_r = world
    rho = params[5]
    x, y, z = new_pos[k, i, 0], new_pos[k, i, 1], new_pos[k, i, 2]
    _, d1 = _nearest_solid_point(x, y, z, box_min, box_max, sph_c, sph_r)
    d0 = static_dist[row]
    static_dist[row] = d1
    if d1 <= rho:
        return True
    length = _gap(x, y, z, (pos[k, i, 0], pos[k, i, 1], pos[k, i, 2]))
    if alive[k, i] and d0 - length <= rho:  # only then can the segment come nearer
        p0 = pos[k, i].copy()
        return swept_distance(p0, new_pos[k, i] - p0, box_min, box_max, sph_c, sph_r) <= rho
    return False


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
            ox, oy, oz = (
                pos[k, j, 0] - pos[k, i, 0],
                pos[k, j, 1] - pos[k, i, 1],
                pos[k, j, 2] - pos[k, i, 2],
            )
            if ox * ox + oy * oy + oz * oz > reach * reach:
                continue
            rx, ry, rz = (
                vel[k, j, 0] - vel[k, i, 0],
                vel[k, j, 1] - vel[k, i, 1],
                vel[k, j, 2] - vel[k, i, 2],
            )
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
                t = (targets[g, 0], targets[g, 1], targets[g, 2])
                if _gap(pos[k, i, 0], pos[k, i, 1], pos[k, i, 2], t) ** 2 <= radius * radius:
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
                c_sum += share * _gap(x, y, z, (cx, cy, cz))
                d_sum += share * _gap(x, y, z, (targets[g, 0], targets[g, 1], targets[g, 2]))
        center[k] += weight * c_sum
        target[k] += weight * d_sum
