"""Tree to straight-line code: the in-order traversal with register reuse of docs/model.md §3.

A node evaluated into ``tVarR`` evaluates its non-terminal arguments into ``tVar(R + j)``,
j counting the non-terminal arguments before it, and reads terminals directly as
``s.NAME``; the root's value ends in ``tVar0``. The walk keeps its own stack, so depth is
no limit. Only names of the primitive set reach the code: every name is checked here,
whatever built the tree.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from converter.errors import ConvertError
from converter.tree import Node, preorder
from primitives import FUNCTIONS, TERMINALS, Primitive

Operand = int | str  # a register number, or a terminal's name


@dataclass(frozen=True)
class Code:
    """The generated body, the expression that gives the result, and what they use; and
    the same program as data (``program``, ``answer``) for the simulator's compiled run."""

    lines: tuple[str, ...]
    result: str
    terminals: tuple[str, ...]  # in the order the code first reads them
    functions: tuple[str, ...]  # sorted, as an import line should be
    program: tuple[tuple[str | Operand, ...], ...] = ()  # one row per line: (f, dest, *args)
    answer: Operand = 0  # register 0, or the terminal a lone-terminal program returns


def generate(root: Node) -> Code:
    """The straight-line code of the program ``root``; ConvertError for a foreign name."""
    for node in preorder(root):
        _check(node, TERMINALS if node.is_terminal else FUNCTIONS)
    if root.is_terminal:
        return Code((), f"s.{root.name}", (root.name,), (), (), root.name)
    calls = _calls_in_order(root)
    lines = tuple(_line(node, register) for node, register in calls)
    functions = tuple(sorted({node.name for node, _ in calls}, key=str.lower))
    program = tuple(_row(node, register) for node, register in calls)
    return Code(lines, "tVar0", _terminals_read(calls), functions, program, 0)


def _check(node: Node, allowed: Mapping[str, Primitive]) -> None:
    primitive = allowed.get(node.name)
    if primitive is None or not node.name.isidentifier():
        kind = "terminal" if node.is_terminal else "function"
        what = f"expected a {kind} of the primitive set, got {node.name!r}"
        raise ConvertError(what, "<tree>", node.line, node.column)
    if len(node.args) != primitive.arity:
        what = f"{node.name} takes {primitive.arity} arguments, got {len(node.args)}"
        raise ConvertError(what, "<tree>", node.line, node.column)


def _calls_in_order(root: Node) -> list[tuple[Node, int]]:
    """Every function node with its register, in the order their lines run."""
    order: list[tuple[Node, int]] = []
    stack = [(root, 0)]
    while stack:  # parents before children, last argument first: reversed, the run order
        node, register = stack.pop()
        order.append((node, register))
        calls = [arg for arg in node.args if not arg.is_terminal]
        stack.extend((arg, register + j) for j, arg in enumerate(calls))
    return order[::-1]


def _line(node: Node, register: int) -> str:
    args = [f"s.{a}" if isinstance(a, str) else f"tVar{a}" for a in _operands(node, register)]
    return f"tVar{register} = {node.name}({', '.join(args)})"


def _row(node: Node, register: int) -> tuple[str | Operand, ...]:
    """The line as data: (function, destination register, its operands in order)."""
    return (node.name, register, *_operands(node, register))


def _operands(node: Node, register: int) -> list[Operand]:
    """Each argument: a terminal's name, or the register its value is computed into."""
    operands: list[Operand] = []
    j = 0
    for arg in node.args:
        if arg.is_terminal:
            operands.append(arg.name)
        else:
            operands.append(register + j)
            j += 1
    return operands


def _terminals_read(calls: list[tuple[Node, int]]) -> tuple[str, ...]:
    """Terminal names in the order the generated lines first read them."""
    seen: dict[str, None] = {}
    for node, _ in calls:
        seen.update((arg.name, None) for arg in node.args if arg.is_terminal)
    return tuple(seen)
