"""Compiled docs/model.md §4's missions for a whole batch: where each target is, the events
that change the sequence, the recon cells seen, and when the mission is done.

A step's end (fly_step, after the move): the phase of its tick (an event's first step sets
every vehicle's current target to the new sequence's first), every aim where its target is
now, the targets reached, the cells seen, the tally, and whether the mission is done.
reference/mission.py is the same in numpy.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.inputs import MISSIONS, Recon, Scoring, State, Tally, Targets
from simulator.kernels.guard import guard_step, start_goals
from simulator.kernels.spread import spread_sums
from simulator.kernels.types import Array, Vec3

TARGETS, RECON = MISSIONS.index("targets"), MISSIONS.index("recon")  # Scoring.mission
GUARD = MISSIONS.index("guard")


@njit(cache=True, inline="always")
def target_point(targets: Targets, g: int, t: float) -> Vec3:
    """Where target g is at time t (missions.SHAPES: point, path, circle, figure eight)."""
    x, y, z = targets.point[g, 0], targets.point[g, 1], targets.point[g, 2]
    shape = targets.shape[g]
    if shape == 0:
        return x, y, z
    if shape == 1:
        return _along_path(targets, g, t)
    angle = 2.0 * math.pi * t / targets.period[g]
    r = targets.radius[g]
    if shape == 2:
        return x + r * math.cos(angle), y, z + r * math.sin(angle)
    s = math.sin(angle)
    return x + r * s, y, z + r * s * math.cos(angle)


@njit(cache=True, inline="always")
def _along_path(targets: Targets, g: int, t: float) -> Vec3:
    """A path's point at arc length speed · t (closed: round and round; open: its end once
    there)."""
    first, last = targets.path_first[g], targets.path_first[g] + targets.path_rows[g] - 1
    along, w = targets.along, targets.waypoints
    total = along[last]
    s = targets.speed[g] * t
    s = np.fmod(s, total) if targets.closed[g] else min(s, total)
    for j in range(first, last):
        length = along[j + 1] - along[j]
        if s <= along[j + 1] and length > 0:
            f = (s - along[j]) / length
            return (
                w[j, 0] + f * (w[j + 1, 0] - w[j, 0]),
                w[j, 1] + f * (w[j + 1, 1] - w[j, 1]),
                w[j, 2] + f * (w[j + 1, 2] - w[j, 2]),
            )
    return w[last, 0], w[last, 1], w[last, 2]


@njit(cache=True, inline="always")
def target_points(targets: Targets, t: float) -> Array:
    """Every target's position at t (G, 3): the points themselves where none moves."""
    if not targets.moving:
        return targets.point
    out = np.empty((targets.point.shape[0], 3))
    for g in range(out.shape[0]):
        out[g, 0], out[g, 1], out[g, 2] = target_point(targets, g, t)
    return out


@njit(cache=True, inline="always")
def phase_of(targets: Targets, tick: int) -> int:
    """The phase (target sequence) that holds at the end of step ``tick``."""
    phase = 0
    for p in range(targets.phase_tick.shape[0]):
        if targets.phase_tick[p] <= tick:
            phase = p
    return phase


@njit(cache=True, inline="always")
def aim_all(state: State, points: Array, last: int) -> None:
    """Every vehicle's aim: its current target's position in ``points``."""
    reached, aim = state.reached, state.aim
    for k in range(reached.shape[0]):
        for i in range(reached.shape[1]):
            g = min(reached[k, i], last)
            for c in range(3):
                aim[k, i, c] = points[g, c]


@njit(cache=True, inline="always")
def start_aims(state: State, scoring: Scoring) -> None:
    """The aims at time 0 (each vehicle's current target is the first; on a guard mission
    its own, kernels/guard.py)."""
    if scoring.mission == GUARD:
        start_goals(state, scoring.teams)
    if scoring.mission != RECON:
        aim_all(state, target_points(scoring.targets, 0.0), scoring.targets.phase_last[0])


@njit(cache=True, inline="always")
def mission_step(
    state: State, scoring: Scoring, tally: Tally, tick: int, time: float, crashed: bool = True
) -> None:
    """The end of the step ``tick`` (ending at ``time``): docs/model.md §5 steps 6–7;
    ``crashed``: whether a vehicle crashed in it (else the mission can be done in it only
    if a vehicle passed its last target, or an event came)."""
    if scoring.mission == GUARD:
        guard_step(state, scoring, tally, time)
        return
    if scoring.mission == RECON:
        see_cells(state, scoring.recon, tally)
        accumulate(state, scoring, tally)
        for k in range(state.alive.shape[0]):
            share = tally.seen_count[k] / scoring.recon.cells
            tally.coverage[k, tick - 1] = share
            if math.isnan(tally.done[k]) and tally.seen_count[k] == scoring.recon.cells:
                tally.done[k] = time
        return
    targets = scoring.targets
    phase = phase_of(targets, tick)
    last = targets.phase_last[phase]
    points = target_points(targets, time)
    came = phase > 0 and targets.phase_tick[phase] == tick  # an event, in this step
    if came:  # the new sequence's first is every vehicle's current target
        state.reached[:] = targets.phase_first[phase]
    if came or targets.moving:
        aim_all(state, points, last)
    finished = reach_targets(state, scoring, tally, points, last)
    accumulate(state, scoring, tally)
    if phase == targets.phase_tick.shape[0] - 1 and (finished or crashed or came):
        _check_done(state, tally, last, time)  # (no event still to come)


@njit(cache=True, inline="always")
def _check_done(state: State, tally: Tally, last: int, time: float) -> None:
    """Each trial not yet done is done if some vehicle lives and every live one is past
    its last target (the loop stops at the first that is not: most steps, at once)."""
    alive, reached = state.alive, state.reached
    for k in range(alive.shape[0]):
        if not math.isnan(tally.done[k]):
            continue
        done, some = True, False
        for i in range(alive.shape[1]):
            if alive[k, i]:
                some = True
                if reached[k, i] <= last:
                    done = False
                    break
        if done and some:
            tally.done[k] = time


@njit(cache=True, inline="always")
def reach_targets(state: State, scoring: Scoring, tally: Tally, points: Array, last: int) -> bool:
    """A live vehicle within the target radius of its current target (where it is now)
    moves on to the next; past the last, its current target stays the last. Whether one
    passed its last."""
    finished = False
    pos, alive, reached, aim = state.pos, state.alive, state.reached, state.aim
    r2 = scoring.target_radius * scoring.target_radius
    # within_target is reported on a tracking mission: on targets, a vehicle past its last
    # is not even measured (a fixed sequence's flight as fast as before missions)
    counting = scoring.mission != TARGETS
    price = scoring.weight * scoring.worth  # tracking's A: each live vehicle off its target
    for k in range(alive.shape[0]):
        away = 0
        for i in range(alive.shape[1]):
            if not alive[k, i] or (reached[k, i] > last and not counting):
                continue
            d2 = 0.0
            for c in range(3):
                d2 += (pos[k, i, c] - aim[k, i, c]) ** 2
            if d2 > r2:
                away += 1
                continue
            tally.within[k, i] += 1
            if reached[k, i] <= last:
                reached[k, i] += 1
                tally.hits[k, i] += 1
                finished = finished or reached[k, i] > last
                g = min(reached[k, i], last)
                for c in range(3):
                    aim[k, i, c] = points[g, c]
        if counting:
            tally.mission[k] += price * away
    return finished


@njit(cache=True, inline="always")
def accumulate(state: State, scoring: Scoring, tally: Tally) -> None:
    """C adds w · mean over live i of ‖p_i − centre‖; D adds w · mean ‖p_i − aim_i‖, or on a
    recon mission U adds w · worth · n · the share of cells unseen (w = dt / 0.05; with
    tally_over "all" the means are over all n vehicles, a crashed one adding 0; the
    centre is the live vehicles' either way)."""
    alive, n = state.alive, state.alive.shape[1]
    recon = scoring.mission == RECON
    for k in range(alive.shape[0]):
        count, c_sum, d_sum = spread_sums(
            state.pos, alive, state.aim, k, scoring.teams.team, -1, n, scoring.over_all,
            not recon,
        )  # fmt: skip
        if count == 0:
            continue
        tally.center[k] += scoring.weight * c_sum
        if recon:
            cells = scoring.recon.cells
            unseen = (cells - tally.seen_count[k]) / cells
            tally.mission[k] += scoring.weight * scoring.worth * n * unseen
        else:
            tally.target[k] += scoring.weight * d_sum


@njit(cache=True, inline="always")
def cell_centre(recon: Recon, ix: int, iy: int, iz: int) -> Vec3:
    low, side = recon.low, recon.side
    return low[0] + (ix + 0.5) * side, low[1] + (iy + 0.5) * side, low[2] + (iz + 0.5) * side


@njit(cache=True, inline="always")
def _cell_range(p: float, low: float, side: float, reach: float, count: int) -> tuple[int, int]:
    """The cells along an axis whose centres may lie within ``reach`` of p (one more each
    side than the rounding could need; the distance test decides)."""
    first = math.floor((p - reach - low) / side - 0.5)
    last = math.ceil((p + reach - low) / side - 0.5)
    return max(0, min(first, count)), min(count - 1, max(last, -1))


@njit(cache=True, inline="always")
def see_cells(state: State, recon: Recon, tally: Tally) -> None:
    """Each trial's swarm sees the cells whose centre is within view_radius of a live
    vehicle's centre (and shares them: one set per trial)."""
    pos, alive, seen = state.pos, state.alive, state.seen
    nx, ny, nz = recon.counts[0], recon.counts[1], recon.counts[2]
    r, r2 = recon.view_radius, recon.view_radius**2
    for k in range(alive.shape[0]):
        for i in range(alive.shape[1]):
            if not alive[k, i]:
                continue
            px, py, pz = pos[k, i, 0], pos[k, i, 1], pos[k, i, 2]
            x0, x1 = _cell_range(px, recon.low[0], recon.side, r, nx)
            y0, y1 = _cell_range(py, recon.low[1], recon.side, r, ny)
            z0, z1 = _cell_range(pz, recon.low[2], recon.side, r, nz)
            for ix in range(x0, x1 + 1):
                for iy in range(y0, y1 + 1):
                    for iz in range(z0, z1 + 1):
                        cx, cy, cz = cell_centre(recon, ix, iy, iz)
                        d2 = (cx - px) ** 2 + (cy - py) ** 2 + (cz - pz) ** 2
                        c = (ix * ny + iy) * nz + iz
                        if d2 <= r2 and not seen[k, c]:
                            seen[k, c] = True
                            tally.seen_count[k] += 1


@njit(cache=True, inline="always")
def nearest_unseen(state: State, recon: Recon, table: Array) -> None:
    """getNearestUnseen: each row's vector to the nearest cell its swarm has not seen (the
    lowest index among equals); zero when every cell is seen (rows left as zeroed)."""
    pos, seen = state.pos.reshape(-1, 3), state.seen
    n = state.alive.shape[1]
    ny, nz = recon.counts[1], recon.counts[2]
    unseen = np.empty((recon.cells, 3))
    for k in range(seen.shape[0]):
        count = 0
        for c in range(recon.cells):
            if not seen[k, c]:
                ix, rest = c // (ny * nz), c % (ny * nz)
                cx, cy, cz = cell_centre(recon, ix, rest // nz, rest % nz)
                unseen[count, 0], unseen[count, 1], unseen[count, 2] = cx, cy, cz
                count += 1
        for m in range(k * n, (k + 1) * n):
            best, at = np.inf, -1
            for u in range(count):
                d2 = (unseen[u, 0] - pos[m, 0]) ** 2 + (unseen[u, 1] - pos[m, 1]) ** 2
                d2 += (unseen[u, 2] - pos[m, 2]) ** 2
                if d2 < best:
                    best, at = d2, u
            if at >= 0:
                for c in range(3):
                    table[m, c] = unseen[at, c] - pos[m, c]
