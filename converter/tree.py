"""The parsed program: a tree of primitive names, walked without recursion.

Trees may be very deep (a chain of 10,000 nested calls is legal input), so nothing here
recurses: every walk keeps its own stack.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Node:
    """One primitive applied to its arguments; a terminal has none.

    ``line`` and ``column`` (1-based) say where the name stood in the source, 0 when the
    node was built by hand; they do not take part in comparisons.
    """

    name: str
    args: tuple[Node, ...] = ()
    line: int = field(default=0, compare=False, repr=False)
    column: int = field(default=0, compare=False, repr=False)

    @property
    def is_terminal(self) -> bool:
        return not self.args


def preorder(root: Node) -> Iterator[Node]:
    """Every node, parents before children, arguments left to right."""
    stack = [root]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(node.args))


def to_sexpr(root: Node) -> str:
    """The one-line s-expression of the tree, without redundant parentheses.

    >>> to_sexpr(Node("vAdd", (Node("unitVector"), Node("doubleVector"))))
    '(vAdd unitVector doubleVector)'
    """
    parts: list[str] = []
    stack: list[Node | str] = [root]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            parts.append(item)
        elif item.is_terminal:
            parts.append(" " + item.name)
        else:
            parts.append(" (" + item.name)
            stack.append(")")
            stack.extend(reversed(item.args))
    return "".join(parts)[1:]


def depth(root: Node) -> int:
    """Depth counted in nodes: a lone terminal has depth 1 (ECJ's convention)."""
    deepest = 0
    stack = [(root, 1)]
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        stack.extend((arg, level + 1) for arg in node.args)
    return deepest
