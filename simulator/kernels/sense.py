"""Compiled senses of docs/model.md §2 (and the hand-coded controllers', §8) for a whole batch.

One call fills a table of every sense asked for, each pair of the pair list measured once
for both of its vehicles. reference/sense.py computes the same from dense n × n tables.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.inputs import Scoring, Sensing, Solids, State
from simulator.kernels.geometry import nearest_solid
from simulator.kernels.mission import nearest_unseen
from simulator.kernels.types import Array

# Rows of the sense table, in this order; ``wants[row]`` asks for one.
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
    "getClosestOtherRole",
    "getNearestUnseen",
    "getClosestEnemy",
)


@njit(cache=True, inline="always")
def sense_all(
    state: State,
    scoring: Scoring,
    sensing: Sensing,
    solids: Solids,
    wants: Array,
    first: Array,
    second: Array,
    out: Array,
) -> None:
    """out[s, m] for each wanted sense s and flat row m (the wanted rows zeroed by the
    caller; the others are left as they are). Dead vehicles see nobody and nobody sees
    them; the nearest neighbour among equals is the lowest index."""
    pos = state.pos.reshape(-1, 3)
    if wants[8]:
        _obstacle_offsets(pos, sensing, solids, out[8])
    if wants[9]:
        _target_offsets(pos, state.aim.reshape(-1, 3), out[9])
    if wants[10]:
        _other_role_offsets(pos, sensing, first, second, out[10])
    if wants[11]:
        nearest_unseen(state, scoring.recon, out[11])
    if wants[12]:  # the other team, on a guard mission: the other role, as above
        if wants[10]:
            out[12][:] = out[10]
        else:
            _other_role_offsets(pos, sensing, first, second, out[12])
    if not (wants[:8].any()):
        return
    rows, vel = pos.shape[0], state.vel.reshape(-1, 3)
    subsets = wants[3] or wants[4] or wants[6] or wants[7]
    sums_wanted = wants[0] or wants[1] or wants[5] or subsets
    counts = np.zeros((rows, 5 if subsets else 1))  # all, then the four subsets
    sums = np.zeros((rows if sums_wanted else 1, 7, 3))  # position, velocity, heading, subsets
    best = np.full(rows, np.inf)
    nearest = np.full(rows, -1)
    headings = _headings(vel, wants[5])
    flags = (subsets, sums_wanted)
    _accumulate(
        pos, vel, headings, sensing, wants, flags, first, second, counts, sums, best, nearest
    )
    _finish(pos, wants, subsets, sensing.center_sign, counts, sums, nearest, out)


@njit(cache=True, inline="always")
def _other_role_offsets(
    pos: Array, sensing: Sensing, first: Array, second: Array, table: Array
) -> None:
    """getClosestOtherRole (and getClosestEnemy, on a guard mission whose teams are the
    roles): the nearest vehicle of another role that each sees (within its own sensor
    radius), less own position; zero where there is none (or no roles)."""
    roles, n = sensing.roles, sensing.roles.shape[0]
    if n == 0:
        return
    r2 = sensing.radius**2  # the longest sensor's
    radii, kinds = sensing.radii, sensing.radii.shape[0]
    best, nearest = np.full(pos.shape[0], np.inf), np.full(pos.shape[0], -1)
    for p in range(first.shape[0]):
        a, b = first[p], second[p]
        if roles[a % n] == roles[b % n]:
            continue
        dx, dy, dz = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > r2:
            continue
        if (kinds == 0 or d2 <= radii[a % kinds] ** 2) and (
            d2 < best[a] or (d2 == best[a] and b < nearest[a])
        ):
            best[a], nearest[a] = d2, b
        if (kinds == 0 or d2 <= radii[b % kinds] ** 2) and (
            d2 < best[b] or (d2 == best[b] and a < nearest[b])
        ):
            best[b], nearest[b] = d2, a
    for m in range(pos.shape[0]):
        if nearest[m] >= 0:
            for c in range(3):
                table[m, c] = pos[nearest[m], c] - pos[m, c]


@njit(cache=True, inline="always")
def _headings(vel: Array, wanted: bool) -> Array:
    """Each row's unit velocity (what getAvgHeading averages), once a step rather than
    once a pair; an empty table when it is not wanted."""
    units = np.empty((vel.shape[0] if wanted else 0, 3))
    for m in range(units.shape[0]):
        speed = math.sqrt(vel[m, 0] ** 2 + vel[m, 1] ** 2 + vel[m, 2] ** 2)
        for c in range(3):
            units[m, c] = vel[m, c] / speed
    return units


@njit(cache=True, inline="always")
def _accumulate(
    pos: Array,
    vel: Array,
    headings: Array,
    sensing: Sensing,
    wants: Array,
    flags: tuple[bool, bool],
    first: Array,
    second: Array,
    counts: Array,
    sums: Array,
    best: Array,
    nearest: Array,
) -> None:
    """``flags``: whether a subset sense is wanted, and whether any sum is (sense_all)."""
    subsets, summing = flags
    r2 = sensing.radius**2  # the longest sensor's
    radii, kinds = sensing.radii, sensing.radii.shape[0]  # each vehicle's, if they differ
    crowded, isolated = sensing.r_crowded**2, sensing.r_isolated**2
    d_min, d_comfort = sensing.d_min**2, sensing.d_comfort**2
    centre, velocity, heading = wants[1], wants[0], wants[5]
    # on a guard mission a vehicle's neighbours are its own team's (roles are the teams)
    within, roles, n = sensing.within_team, sensing.roles, sensing.roles.shape[0]
    for p in range(first.shape[0]):
        a, b = first[p], second[p]
        if within and roles[a % n] != roles[b % n]:
            continue
        dx, dy, dz = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
        d2 = dx * dx + dy * dy + dz * dz
        if d2 > r2:
            continue  # (a sum not asked for stays zero: its row is not read)
        # of vehicles of different sensors, one may see the other and not be seen
        sees_a = kinds == 0 or d2 <= radii[a % kinds] ** 2
        sees_b = kinds == 0 or d2 <= radii[b % kinds] ** 2
        # each side written out: most programs sense only the nearest, and this loop then
        # runs in a third less time than one over the two sides (no helper: an inlined
        # function rebinds its arrays, a reference count each, per pair)
        if sees_a and (d2 < best[a] or (d2 == best[a] and b < nearest[a])):
            best[a], nearest[a] = d2, b
        if sees_b and (d2 < best[b] or (d2 == best[b] and a < nearest[b])):
            best[b], nearest[b] = d2, a
        counts[a, 0] += sees_a
        counts[b, 0] += sees_b
        if not summing:
            continue
        # the four subsets: away, closer, avoid, center
        inside = (d2 < crowded, d2 > isolated, d2 < d_min, d2 > d_comfort)
        for side in range(2):
            me, other = (a, b) if side == 0 else (b, a)
            if not (sees_a if side == 0 else sees_b):
                continue
            if centre:
                for c in range(3):
                    sums[me, 0, c] += pos[other, c]
            if velocity:
                for c in range(3):
                    sums[me, 1, c] += vel[other, c]
            if heading:
                for c in range(3):
                    sums[me, 2, c] += headings[other, c]
            if not subsets:
                continue
            for subset in range(4):
                if inside[subset]:
                    counts[me, 1 + subset] += 1
                    for c in range(3):
                        sums[me, 3 + subset, c] += pos[other, c]


@njit(cache=True, inline="always")
def _finish(
    pos: Array,
    wants: Array,
    subsets: bool,
    center_sign: float,
    counts: Array,
    sums: Array,
    nearest: Array,
    out: Array,
) -> None:
    """The wanted neighbour senses from the sums (an unwanted row stays as it was);
    ``subsets``: any of the four subset senses is wanted; ``center_sign``: centerVector's
    sign, −1 for equation 13's (own − other)."""
    velocity, centre, closest, heading = wants[0], wants[1], wants[2], wants[5]
    means = velocity or centre or heading
    for m in range(counts.shape[0]):
        count = counts[m, 0]
        if count == 0:
            continue
        if closest:  # (most programs sense only this: then the means are skipped whole)
            for c in range(3):
                out[2, m, c] = pos[nearest[m], c] - pos[m, c]
        if means:
            for c in range(3):
                if velocity:
                    out[0, m, c] = sums[m, 1, c] / count
                if centre:
                    out[1, m, c] = sums[m, 0, c] / count - pos[m, c]
                if heading:
                    out[5, m, c] = sums[m, 2, c] / count
        if not subsets:
            continue
        for subset in range(4):
            row = (3, 4, 6, 7)[subset]  # away, closer, avoid, center
            if counts[m, 1 + subset] > 0 and wants[row]:
                # away and avoid point from the others; center as equation 13 is read
                sign = -1.0 if subset in (0, 2) else (center_sign if subset == 3 else 1.0)
                for c in range(3):
                    mean = sums[m, 3 + subset, c] / counts[m, 1 + subset]
                    out[row, m, c] = sign * (mean - pos[m, c])


@njit(cache=True, inline="always")
def _target_offsets(pos: Array, aim: Array, table: Array) -> None:
    """getTargetPosition: the current target, where it is now, less own position."""
    for m in range(pos.shape[0]):
        for c in range(3):
            table[m, c] = aim[m, c] - pos[m, c]


@njit(cache=True, inline="always")
def _obstacle_offsets(pos: Array, sensing: Sensing, solids: Solids, table: Array) -> None:
    """getClosestObstacle: for the solid whose surface is nearest and within the sensor
    radius, its position (or, with obstacle_sense "surface", that nearest point) less own."""
    near, dist = np.empty_like(pos), np.empty(pos.shape[0])
    which = np.empty(pos.shape[0], np.int64)
    nearest_solid(pos, solids, near, dist, which)
    radii, kinds = sensing.radii, sensing.radii.shape[0]  # each vehicle's, if they differ
    for m in range(pos.shape[0]):
        radius = radii[m % kinds] if kinds else sensing.radius
        if dist[m] <= radius:  # so a solid there is (which[m] ≥ 0)
            for c in range(3):
                at = solids.position[which[m], c] if sensing.obstacle_position else near[m, c]
                table[m, c] = at - pos[m, c]
