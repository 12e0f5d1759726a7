"""The compiled register machine: a controller's PROGRAM run for every row of the batch.

Every line applies one function of the primitive set (its row form, through
primitives.operations.apply_line) to up to four slots of ``values`` row by row and writes
another;
the lines run in order, as control(s) runs them, and give the same bits (a test holds them
to control(s)). ``layout`` is where the slots are.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from primitives.operations import apply_line
from simulator.kernels.sense import SENSE_ROWS
from simulator.kernels.types import Array

_SENSES = len(SENSE_ROWS)


@njit(cache=True)
def layout(registers: int) -> tuple[int, int, int, int]:
    """Where ``values`` holds what a line may read, after ``registers`` registers: the
    first sense row (then SENSE_ROWS in order), the velocities, the positions and the
    first constant terminal (then primitives.CONSTANTS in order)."""
    return registers, registers + _SENSES, registers + _SENSES + 1, registers + _SENSES + 2


@njit(cache=True, inline="always")
def machine_values(registers: int, constants: Array, rows: int) -> Array:
    """The machine's ``values`` (slots, rows, 3) for a program of ``registers`` registers:
    zeros, but for the constant terminals (``constants``, (C, 3)) in their slots."""
    first_constant = layout(registers)[3]
    values = np.zeros((first_constant + constants.shape[0], rows, 3))
    for c in range(constants.shape[0]):
        for m in range(rows):
            for k in range(3):
                values[first_constant + c, m, k] = constants[c, k]
    return values


@njit(cache=True, error_model="numpy")
def run_program(
    ops: Array, dest: Array, operands: Array, line_role: Array, values: Array, masks: Array
) -> None:
    """Run the lines over the rows of ``values`` (slots, rows, 3), each line on the rows
    where ``masks`` (roles, rows) of its role is set, in place (a crashed vehicle's rows,
    and another role's, are left as they were: nobody reads them)."""
    for line in range(ops.shape[0]):
        a, b, c, e = operands[line, 0], operands[line, 1], operands[line, 2], operands[line, 3]
        apply_line(ops[line], values, dest[line], a, b, c, e, masks[line_role[line]])


@njit(cache=True, inline="always")
def role_masks(alive: Array, row_role: Array, masks: Array) -> None:
    """``masks[k, r]``: row r is a live vehicle of role k."""
    masks[:] = False
    for r in range(alive.shape[0]):
        if alive[r]:
            masks[row_role[r], r] = True


@njit(cache=True, inline="always")
def desired_velocities(values: Array, results: Array, row_role: Array, out: Array) -> Array:
    """Each row's desired velocity: its role's result slot (``out`` filled for several
    roles; one role's is its result slot itself)."""
    if results.shape[0] == 1:
        return values[results[0]]
    for r in range(row_role.shape[0]):
        for k in range(3):
            out[r, k] = values[results[row_role[r]], r, k]
    return out
