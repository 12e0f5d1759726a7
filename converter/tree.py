"""The parsed program: a tree of primitive names, walked without recursion.

Trees may be very deep (a chain of 10,000 nested calls is legal input), so nothing here
recurses: every walk keeps its own stack.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from primitives import trees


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


def as_tree(root: Node) -> trees.Tree:
    """The program as primitives.trees' nested tuples."""
    return trees.from_nodes(root, lambda node: node.name, lambda node: node.args)


def to_sexpr(root: Node) -> str:
    """The one-line s-expression of the tree, without redundant parentheses.

    >>> to_sexpr(Node("vAdd", (Node("unitVector"), Node("doubleVector"))))
    '(vAdd unitVector doubleVector)'
    """
    return trees.to_sexpr(as_tree(root))


def depth(root: Node) -> int:
    """Depth counted in nodes: a lone terminal has depth 1 (ECJ's convention)."""
    return trees.depth(as_tree(root))
