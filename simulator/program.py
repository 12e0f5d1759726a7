"""A controller module's PROGRAM (the converter's data form of its code) as the compiled
register machine's input, checked.

The machine (kernels/program.py) keeps every value a line may read in one array of rows,
``values`` (slots, rows, 3): the registers first, then the sense table's rows
(kernels.SENSE_ROWS), the velocities, the positions and the constant terminals
(kernels.program.layout). Each line is (function code, destination slot, four operand
slots: the function's, the first repeated past its arity); the result is a slot.
"""

from __future__ import annotations

from types import ModuleType
from typing import NamedTuple

import numpy as np

from primitives import CONSTANTS, FUNCTIONS, TERMINALS
from primitives.operations import CODES
from simulator.errors import SimulationError
from simulator.kernels import SENSE_ROWS
from simulator.kernels.program import layout

MAX_REGISTERS = 10_000  # a depth-17 tree needs at most 17
_CONSTANTS = tuple(CONSTANTS)


class Program(NamedTuple):
    ops: np.ndarray  # (L,) function codes (primitives.operations.CODES)
    dest: np.ndarray  # (L,) slots
    operands: np.ndarray  # (L, 4) slots (the first again past the function's arity)
    result: int  # the slot whose rows are the desired velocities
    registers: int  # slots 0 … registers − 1
    constants: np.ndarray  # (C, 3) the constant terminals' values, in their slots' order


def slots(registers: int) -> dict[str, int]:
    """Each terminal's slot after ``registers`` registers (kernels.program.layout)."""
    senses, velocity, position, first_constant = layout(registers)
    table = {name: senses + row for row, name in enumerate(SENSE_ROWS)}
    table |= {"myCurVelocity": velocity, "myCurPosition": position}
    table |= {name: first_constant + c for c, name in enumerate(_CONSTANTS)}
    return table


def program_of(module: ModuleType, label: str) -> Program | None:
    """The module's PROGRAM and RESULT as a Program; None for a module without them (it
    runs through control(s)); SimulationError for a malformed one."""
    rows = getattr(module, "PROGRAM", None)
    if rows is None:
        return None
    where = f"controller {label}: PROGRAM"
    if not isinstance(rows, tuple | list):
        raise SimulationError(f"{where}: expected a tuple of rows, got {type(rows).__name__}")
    terminals = set(getattr(module, "TERMINALS", TERMINALS))
    registers = 1 + max((_register(r, i, where) for i, r in enumerate(rows)), default=-1)
    table = slots(registers)
    written: set[int] = set()
    lines = [_line(row, i, where, table, written, terminals) for i, row in enumerate(rows)]
    result = _operand(
        getattr(module, "RESULT", None), f"{where}: RESULT", table, written, terminals
    )
    columns = np.array(lines, np.int64).reshape(-1, 6)
    ops, dest = np.ascontiguousarray(columns[:, 0]), np.ascontiguousarray(columns[:, 1])
    operands = np.ascontiguousarray(columns[:, 2:])
    constants = np.array([CONSTANTS[c] for c in _CONSTANTS], float).reshape(-1, 3)
    return Program(ops, dest, operands, result, registers, constants)


def _register(row: object, i: int, where: str) -> int:
    if not (isinstance(row, tuple | list) and len(row) >= 3):
        raise SimulationError(
            f"{where} row {i}: expected (function, register, operands...), got {row!r}"
        )
    dest = row[1]
    if isinstance(dest, bool) or not isinstance(dest, int) or not 0 <= dest < MAX_REGISTERS:
        raise SimulationError(
            f"{where} row {i}: expected a register 0 … {MAX_REGISTERS - 1}, got {dest!r}"
        )
    return dest


def _line(
    row: tuple | list, i: int, where: str, table: dict, written: set, terminals: set
) -> tuple:
    name, dest, *args = row
    function = FUNCTIONS.get(name) if isinstance(name, str) else None
    if function is None:
        raise SimulationError(
            f"{where} row {i}: expected a function of the primitive set, got {name!r}"
        )
    here = f"{where} row {i} ({name})"
    if len(args) != function.arity:
        plural = "" if function.arity == 1 else "s"
        raise SimulationError(f"{here}: takes {function.arity} operand{plural}, got {len(args)}")
    slots_read = [_operand(a, here, table, written, terminals) for a in args]
    slots_read += [slots_read[0]] * (4 - len(slots_read))
    written.add(dest)
    return CODES[name], dest, *slots_read


def _operand(x: object, where: str, table: dict, written: set, terminals: set) -> int:
    """The slot of a register (written by an earlier line) or of a terminal the module reads."""
    if isinstance(x, str):
        if x not in TERMINALS or x not in terminals:
            raise SimulationError(f"{where}: expected a terminal among TERMINALS, got {x!r}")
        return table[x]
    if isinstance(x, bool) or not isinstance(x, int) or x not in written:
        raise SimulationError(
            f"{where}: expected a register written by an earlier row or a terminal, got {x!r}"
        )
    return x
