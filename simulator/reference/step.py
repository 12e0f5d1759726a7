"""One control step of reference, in numpy (kernels/step.py's oracle): the same order of
constrain, (the point mass's forces,) test points along the move, retire, settle, fuel,
and the mission's step."""

from __future__ import annotations

import numpy as np

from simulator.inputs import Inputs, State, Tally
from simulator.kernels.noise import ACTUATOR, perturb
from simulator.kernels.types import Array
from simulator.reference.collide import pair_contacts, static_contacts
from simulator.reference.dynamics import constrain_all, row_max_speeds
from simulator.reference.mission import mission_step
from simulator.reference.pairs import find_pairs
from simulator.reference.physics import fly_point_masses
from simulator.reference.sense import sense_all


def sense_step(
    state: State, inputs: Inputs, grid: bool, wants: Array, table: Array
) -> tuple[Array, Array]:
    first, second = find_pairs(state.pos, state.alive, inputs.pair_radius, grid)
    if wants.any():
        sense_all(state, inputs.scoring, inputs.sensing, inputs.solids, wants, first, second, table)
    return first, second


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
    motion, body = inputs.motion, inputs.body
    pos, vel = state.pos.reshape(-1, 3), state.vel.reshape(-1, 3)
    alive = state.alive.reshape(-1)
    new_vel = vel.copy()  # a crashed vehicle's row stays as it was
    constrain_all(vel, desired, motion, new_vel, alive)
    noise = inputs.noise
    if noise.actuator > 0:  # the trial's noise stream is an input, shared with the kernels
        n, tick = state.alive.shape[1], round(time / motion.dt)
        perturb(new_vel, noise.keys, n, tick, ACTUATOR, noise.actuator, noise.relative)
        speed = np.linalg.norm(new_vel, axis=1, keepdims=True)
        limit = row_max_speeds(motion, len(alive))[:, None]
        new_vel *= np.clip(speed, motion.min_speed, limit) / speed
    point_mass = inputs.physics.point_mass
    if point_mass:  # the forces move it (reference/physics.py)
        end = pos.copy()
        t0, physics = time - motion.dt, inputs.physics
        thrust = fly_point_masses(pos, vel, new_vel, alive, physics, motion.dt, t0, end, new_vel)
        effort = np.linalg.norm(thrust, axis=1) / physics.mass * motion.dt
    else:
        effort = np.linalg.norm(new_vel - vel, axis=1)
    cause = np.zeros(len(alive), np.int64)
    testing = alive.copy()
    last = pos.copy()
    crash_time, crash_cause = tally.crash_time.reshape(-1), tally.crash_cause.reshape(-1)
    for s in range(1, body.substeps + 1):
        along = motion.dt * (s / body.substeps)
        if not point_mass:
            now = pos + new_vel * along
        elif s == body.substeps:
            now = end.copy()
        else:  # on the chord of the point mass's path
            now = pos + (end - pos) * (s / body.substeps)
        static_contacts(last, now, new_vel, testing, body, inputs.solids, static_dist, cause)
        pair_contacts(now, new_vel, testing, body, body.both_crash, first, second, cause)
        new = testing & (cause > 0)
        crash_time[new], crash_cause[new] = time - motion.dt + along, cause[new]
        testing &= ~new
        last[testing] = now[testing]
    pos[alive] = last[alive]
    flying = alive & (cause == 0)
    vel[flying] = new_vel[flying]
    alive &= cause == 0
    n = state.alive.shape[1]
    tally.fuel[...] += np.where(flying, effort, 0.0).reshape(-1, n).sum(axis=1)
    mission_step(state, inputs.scoring, tally, round(time / motion.dt), time)
