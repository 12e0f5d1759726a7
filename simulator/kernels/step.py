"""Compiled docs/model.md §5 steps 3–7 for a whole batch: constrain, move, collide, and the
mission's step (kernels/mission.py: targets, recon cells, tally).

Within a control step every vehicle flies straight at its new velocity with its cone
along it, so contact is tested at ``body.substeps`` evenly spaced points of that straight
move, the last at its end (by default that one alone). Under ``dynamics = "point-mass"``
the forces move it (kernels/physics.py) and the test points lie on the chord from its
start to where they took it, its cone along its velocity at the end. A vehicle that
crashes stays where it was at the previous test point and leaves the world; its crash
time is the test's. reference/step.py is the same in numpy.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.inputs import Inputs, State, Tally
from simulator.kernels.collide import pair_contacts, static_contacts
from simulator.kernels.dynamics import constrain_all
from simulator.kernels.mission import mission_step
from simulator.kernels.noise import ACTUATOR, clamp_speeds, perturb
from simulator.kernels.pairs import find_pairs
from simulator.kernels.physics import fly_point_masses
from simulator.kernels.sense import sense_all
from simulator.kernels.types import Array


@njit(cache=True, inline="always")
def sense_step(
    state: State, inputs: Inputs, grid: bool, wants: Array, table: Array
) -> tuple[Array, Array]:
    """The part of a step before the controller: the senses asked for (``wants``) in
    ``table`` from the pair list at the step's start, and the pairs of that list that can
    touch during the step (for fly_step's contacts)."""
    first, second = find_pairs(state.pos, state.alive, inputs.pair_radius, grid)
    if wants.any():
        sense_all(state, inputs.scoring, inputs.sensing, inputs.solids, wants, first, second, table)
    return _within(state.pos.reshape(-1, 3), first, second, inputs.touch_radius)


@njit(cache=True, inline="always")
def _within(pos: Array, first: Array, second: Array, radius: float) -> tuple[Array, Array]:
    """The pairs (in their order) whose centres are within ``radius``: a vehicle moves at
    most max_speed · dt in a step, so only these may touch in it; pair_contacts skips the
    others anyway, at a cost per pair (most of the list in a swarm that senses far)."""
    reach2 = radius * radius  # (inputs.touch_radius has the margin for rounding)
    keep = np.empty(first.shape[0], np.int64)
    count = 0
    for p in range(first.shape[0]):
        a, b = first[p], second[p]
        gap2 = (pos[b, 0] - pos[a, 0]) ** 2 + (pos[b, 1] - pos[a, 1]) ** 2
        gap2 += (pos[b, 2] - pos[a, 2]) ** 2
        keep[count] = p
        count += gap2 <= reach2
    keep = keep[:count]
    return first[keep], second[keep]


@njit(cache=True, inline="always")
def fly_step(
    state: State,
    desired: Array,
    inputs: Inputs,
    first: Array,
    second: Array,
    time: float,
    static_dist: Array,
    tally: Tally,
) -> None:
    """One control step ending at ``time``; updates state, static_dist and tally in place.
    first/second: the pairs that can touch in the step (sense_step)."""
    motion, body = inputs.motion, inputs.body
    pos, vel = state.pos.reshape(-1, 3), state.vel.reshape(-1, 3)
    alive = state.alive.reshape(-1)
    new_vel = vel.copy()  # a crashed vehicle's row stays as it was
    constrain_all(vel, desired, motion, new_vel, alive)
    noise = inputs.noise
    if noise.actuator > 0:
        tick = round(time / motion.dt)
        n = state.alive.shape[1]
        perturb(new_vel, noise.keys, n, tick, ACTUATOR, noise.actuator, noise.relative)
        clamp_speeds(new_vel, motion.min_speed, motion.max_speed, motion.speeds)
    point_mass = inputs.physics.point_mass
    end = pos.copy() if point_mass else pos  # where the point mass's forces take it
    effort = np.empty(0)  # a point mass's ‖thrust‖/m · dt (kinematic: ‖v − v0‖, in _settle)
    if point_mass:  # new_vel: what ζ asked for, then what the forces gave
        t0 = time - motion.dt
        physics = inputs.physics
        thrust = fly_point_masses(pos, vel, new_vel, alive, physics, motion.dt, t0, end, new_vel)
        effort = _efforts(thrust, physics.mass, motion.dt)
        first, second = _within(pos, first, second, _touch_radius(pos, end, alive, body.bound))
    cause = np.zeros(alive.shape[0], np.int64)
    testing = alive.copy()
    last, now = pos.copy(), np.empty_like(pos)
    for s in range(1, body.substeps + 1):
        along = motion.dt * (s / body.substeps)
        f = s / body.substeps
        for m in range(pos.shape[0]):
            for c in range(3):
                if not point_mass:  # the straight move at the new velocity
                    now[m, c] = pos[m, c] + new_vel[m, c] * along
                elif s == body.substeps:
                    now[m, c] = end[m, c]
                else:  # test points on the chord of the point mass's path
                    now[m, c] = pos[m, c] + (end[m, c] - pos[m, c]) * f
        static_contacts(last, now, new_vel, testing, body, inputs.solids, static_dist, cause)
        both = body.both_crash
        pair_contacts(now, new_vel, testing, body, both, first, second, cause)
        at = time - motion.dt + along
        _retire(testing, cause, last, now, at, tally, alive.shape[0])
    n = state.alive.shape[1]
    crashed = _settle(pos, vel, alive, last, new_vel, cause, effort, tally.fuel, n)
    mission_step(state, inputs.scoring, tally, round(time / motion.dt), time, crashed)


@njit(cache=True, inline="always")
def _efforts(thrust: Array, mass: float, dt: float) -> Array:
    """Each row's control effort over the step, ‖a‖·dt with a = thrust / mass."""
    out = np.empty(thrust.shape[0])
    for m in range(thrust.shape[0]):
        size = math.sqrt(thrust[m, 0] ** 2 + thrust[m, 1] ** 2 + thrust[m, 2] ** 2)
        out[m] = size / mass * dt
    return out


@njit(cache=True, inline="always")
def _touch_radius(pos: Array, end: Array, alive: Array, bound: float) -> float:
    """Pairs farther apart than this at the step's start cannot touch in it: no vehicle
    moved farther than the longest move of the step (a point mass has no speed limit to
    bound it in advance, as inputs.touch_radius does the kinematic one's)."""
    longest = 0.0
    for m in range(pos.shape[0]):
        if alive[m]:
            move = (end[m, 0] - pos[m, 0]) ** 2 + (end[m, 1] - pos[m, 1]) ** 2
            longest = max(longest, move + (end[m, 2] - pos[m, 2]) ** 2)
    return (2 * bound + 2 * math.sqrt(longest)) * (1 + 1e-9) + 1e-9  # with rounding's margin


@njit(cache=True, inline="always")
def _retire(
    testing: Array, cause: Array, last: Array, now: Array, at: float, tally: Tally, rows: int
) -> None:
    """The newly crashed leave the test; the others' last position moves on."""
    crash_time, crash_cause = tally.crash_time.reshape(-1), tally.crash_cause.reshape(-1)
    for m in range(rows):
        if not testing[m]:
            continue
        if cause[m] > 0:
            testing[m] = False
            crash_time[m], crash_cause[m] = at, cause[m]
        else:
            for c in range(3):
                last[m, c] = now[m, c]


@njit(cache=True, inline="always")
def _settle(
    pos: Array,
    vel: Array,
    alive: Array,
    last: Array,
    new_vel: Array,
    cause: Array,
    effort: Array,
    fuel: Array,
    n: int,
) -> bool:
    """The step's outcome: positions, velocities, the crashed out (whether any did), and
    the fuel of those that flew it (``effort`` each, or where it is empty ‖v − v0‖: the
    kinematic ‖a‖·dt). Trial by trial, vehicle by vehicle: no division a row."""
    crashed = False
    for k in range(fuel.shape[0]):
        spent = 0.0
        for m in range(k * n, (k + 1) * n):
            if not alive[m]:
                continue
            for c in range(3):
                pos[m, c] = last[m, c]
            if cause[m] > 0:
                alive[m], crashed = False, True
                continue
            if effort.shape[0]:
                spent += effort[m]
            else:
                dx, dy = new_vel[m, 0] - vel[m, 0], new_vel[m, 1] - vel[m, 1]
                dz = new_vel[m, 2] - vel[m, 2]
                spent += math.sqrt(dx * dx + dy * dy + dz * dz)
            for c in range(3):
                vel[m, c] = new_vel[m, c]
        fuel[k] += spent
    return crashed
