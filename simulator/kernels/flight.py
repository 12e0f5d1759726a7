"""A whole batch of trials in compiled code: each step's senses, the controller's PROGRAM
on the register machine, and the step kernel, with no Python between steps.

It flies exactly what trial.Flight flies step by step with control(s) (a test holds the
two to the same bits); modules without a PROGRAM, and flights someone watches step by
step (pictures, traces), go through trial.Flight.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from simulator.inputs import Inputs, State, Tally
from simulator.kernels.noise import POSITION, SENSE_CHANNELS, VELOCITY, perturb
from simulator.kernels.program import (
    desired_velocities,
    layout,
    machine_values,
    role_masks,
    run_program,
)
from simulator.kernels.sense import SENSE_ROWS
from simulator.kernels.step import fly_step, sense_step
from simulator.kernels.types import Array

_SENSES = len(SENSE_ROWS)


@njit(cache=True)
def fly_program(
    state: State,
    inputs: Inputs,
    grid: bool,
    wants: Array,
    program: tuple,
    row_role: Array,
    steps: int,
    static_dist: Array,
    tally: Tally,
) -> None:
    """Fly up to ``steps`` steps (fewer once every vehicle has crashed). ``program`` is a
    simulator.program.Program; its slots follow kernels.program.layout. ``row_role``:
    each row's role, the program whose lines and result are its vehicle's."""
    ops, dest, operands, line_role, results, registers, constants = program
    senses, velocity, position, _ = layout(registers)
    rows = state.alive.size
    values = machine_values(registers, constants, rows)
    table = values[senses : senses + _SENSES]
    pos, vel = state.pos.reshape(-1, 3), state.vel.reshape(-1, 3)
    masks = np.zeros((results.shape[0], rows), np.bool_)
    desired = np.zeros((rows, 3))
    for step in range(steps):
        if not state.alive.any():
            return
        for row in range(_SENSES):
            if wants[row]:
                table[row] = 0.0
        pair_first, pair_second = sense_step(state, inputs, grid, wants, table)
        values[velocity] = vel
        values[position] = pos
        if inputs.noise.sensor > 0:
            slots = (senses, velocity, position)
            _sense_noise(values, slots, wants, inputs, state.alive.shape[1], step + 1)
        role_masks(state.alive.reshape(-1), row_role, masks)
        run_program(ops, dest, operands, line_role, values, masks)
        wanted = desired_velocities(values, results, row_role, desired)
        now = (step + 1) * inputs.motion.dt
        fly_step(state, wanted, inputs, pair_first, pair_second, now, static_dist, tally)


@njit(cache=True)
def _sense_noise(
    values: Array, slots: tuple[int, int, int], wants: Array, inputs: Inputs, n: int, tick: int
) -> None:
    """Every sensed slot the program may read, perturbed (channel: its sense row, or
    velocity, position), as senses.Senses perturbs them for control(s); ``slots``: the
    first sense row's, the velocities' and the positions' (kernels.program.layout)."""
    noise = inputs.noise
    senses, velocity, position = slots
    for row in range(_SENSES):
        if wants[row]:
            channel = SENSE_CHANNELS[row]
            perturb(
                values[senses + row], noise.keys, n, tick, channel, noise.sensor, noise.relative
            )
    for channel, slot in ((VELOCITY, velocity), (POSITION, position)):
        perturb(values[slot], noise.keys, n, tick, channel, noise.sensor, noise.relative)
