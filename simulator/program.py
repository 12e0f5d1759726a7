"""A controller module's PROGRAM (the converter's data form of its code), or the PROGRAMS
of its roles, as the compiled register machine's input, checked.

The machine (kernels/program.py) keeps every value a line may read in one array of rows,
``values`` (slots, rows, 3): the registers first, then the sense table's rows
(kernels.SENSE_ROWS), the velocities, the positions and the constant terminals
(kernels.program.layout). Each line is (function code, destination slot, four operand
slots: the function's, the first repeated past its arity); the result is a slot. A module
of several roles (a multi-tree individual's) has one program per role: their lines run
one after the other, each on its own registers and on the rows of its role's vehicles,
and each role's result is a slot.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any, NamedTuple

import numpy as np

from primitives import CONSTANTS, FUNCTIONS, SWARM_TERMINALS, TERMINALS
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
    line_role: np.ndarray  # (L,) the role whose vehicles' rows each line runs on
    results: np.ndarray  # (K,) the slot whose rows are role k's desired velocities
    registers: int  # slots 0 … registers − 1 (the roles' registers one after the other)
    constants: np.ndarray  # (C, 3) the constant terminals' values, in their slots' order


class _Part(NamedTuple):
    """One role's program as the module gives it, and where messages place it."""

    rows: Any  # a tuple of rows, once _parts has checked it
    result: object
    where: str
    result_name: str  # RESULT, or a PROGRAMS pair's "result"


def slots(registers: int) -> dict[str, int]:
    """Each terminal's slot after ``registers`` registers (kernels.program.layout)."""
    senses, velocity, position, first_constant = layout(registers)
    table = {name: senses + row for row, name in enumerate(SENSE_ROWS)}
    table |= {"myCurVelocity": velocity, "myCurPosition": position}
    table |= {name: first_constant + c for c, name in enumerate(_CONSTANTS)}
    return table


def program_of(module: ModuleType, label: str) -> Program | None:
    """The module's PROGRAM and RESULT (or its roles' PROGRAMS) as a Program; None for a
    module without them (it runs through control(s)); SimulationError for a malformed one."""
    parts = _parts(module, label)
    if parts is None:
        return None
    terminals = set(getattr(module, "TERMINALS", SWARM_TERMINALS))
    sizes = [_registers(part) for part in parts]
    offsets = np.cumsum([0, *sizes])
    table = slots(int(offsets[-1]))
    lines, line_role, results = [], [], []
    for role, part in enumerate(parts):
        written: set[int] = set()
        offset = int(offsets[role])
        for i, row in enumerate(part.rows):
            lines.append(_line(row, i, part.where, table, written, terminals, offset))
            line_role.append(role)
        here = f"{part.where}: {part.result_name}"
        results.append(_operand(part.result, here, table, written, terminals, offset))
    columns = np.array(lines, np.int64).reshape(-1, 6)
    ops, dest = np.ascontiguousarray(columns[:, 0]), np.ascontiguousarray(columns[:, 1])
    operands = np.ascontiguousarray(columns[:, 2:])
    constants = np.array([CONSTANTS[c] for c in _CONSTANTS], float).reshape(-1, 3)
    roles, result_slots = np.array(line_role, np.int64), np.array(results, np.int64)
    return Program(ops, dest, operands, roles, result_slots, int(offsets[-1]), constants)


def _parts(module: ModuleType, label: str) -> list[_Part] | None:
    """Each role's rows and result: PROGRAMS' pairs, or PROGRAM and RESULT as one role."""
    where = f"controller {label}"
    programs = getattr(module, "PROGRAMS", None)
    if programs is None:
        rows = getattr(module, "PROGRAM", None)
        if rows is None:
            return None
        parts = [_Part(rows, getattr(module, "RESULT", None), f"{where}: PROGRAM", "RESULT")]
    elif isinstance(programs, tuple | list) and all(_is_pair(p) for p in programs) and programs:
        parts = [
            _Part(rows, result, f"{where}: PROGRAMS[{k}]", "result")
            for k, (rows, result) in enumerate(programs)
        ]
    else:
        raise SimulationError(
            f"{where}: PROGRAMS: expected a tuple of (rows, result) pairs, one per role, "
            f"got {_short(programs)}"
        )
    for part in parts:
        if not isinstance(part.rows, tuple | list):
            raise SimulationError(
                f"{part.where}: expected a tuple of rows, got {type(part.rows).__name__}"
            )
    return parts


def _is_pair(value: object) -> bool:
    return isinstance(value, tuple | list) and len(value) == 2


def _registers(part: _Part) -> int:
    return 1 + max((_register(r, i, part.where) for i, r in enumerate(part.rows)), default=-1)


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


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
    row: tuple | list,
    i: int,
    where: str,
    table: dict,
    written: set,
    terminals: set,
    offset: int = 0,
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
    slots_read = [_operand(a, here, table, written, terminals, offset) for a in args]
    slots_read += [slots_read[0]] * (4 - len(slots_read))
    written.add(dest)
    return CODES[name], dest + offset, *slots_read


def _operand(
    x: object, where: str, table: dict, written: set, terminals: set, offset: int = 0
) -> int:
    """The slot of a register (written by an earlier line of its role's program, which
    starts at ``offset``) or of a terminal the module reads."""
    if isinstance(x, str):
        if x not in TERMINALS or x not in terminals:
            raise SimulationError(f"{where}: expected a terminal among TERMINALS, got {x!r}")
        return table[x]
    if isinstance(x, bool) or not isinstance(x, int) or x not in written:
        raise SimulationError(
            f"{where}: expected a register written by an earlier row or a terminal, got {x!r}"
        )
    return x + offset
