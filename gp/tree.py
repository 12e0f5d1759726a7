"""GP trees as nested tuples: a terminal is its name, a function node is ``(name, *children)``.

Tuples are immutable and hashable, so a subtree can be shared between trees and a population
can be checked for duplicates with a set. A node is addressed by its *path*, the tuple of
child indices from the root: ``()`` is the root, ``(1, 0)`` the first child of the second.

>>> tree = parse("(vAdd unitVector (vSub doubleVector myCurVelocity))")
>>> depth(tree), size(tree)
(3, 5)
>>> to_sexpr(subtree(tree, (1,)))
'(vSub doubleVector myCurVelocity)'
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import TypeGuard

from gp.errors import GPError
from primitives import PRIMITIVES

Tree = str | tuple
Path = tuple[int, ...]

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


def is_terminal(tree: Tree) -> TypeGuard[str]:
    return isinstance(tree, str)


def depth(tree: Tree) -> int:
    """Depth counted in nodes: a lone terminal has depth 1 (ECJ's convention)."""
    if is_terminal(tree):
        return 1
    return 1 + max(depth(child) for child in tree[1:])


def size(tree: Tree) -> int:
    """Number of nodes."""
    if is_terminal(tree):
        return 1
    return 1 + sum(size(child) for child in tree[1:])


def paths(tree: Tree, prefix: Path = ()) -> Iterator[tuple[Path, Tree]]:
    """Every node as ``(path, subtree)``, in prefix order (the root first)."""
    yield prefix, tree
    if not is_terminal(tree):
        for index, child in enumerate(tree[1:]):
            yield from paths(child, (*prefix, index))


def subtree(tree: Tree, path: Path) -> Tree:
    for index in path:
        tree = tree[index + 1]
    return tree


def replace(tree: Tree, path: Path, new: Tree) -> Tree:
    """A copy of ``tree`` with the subtree at ``path`` replaced by ``new``."""
    if not path:
        return new
    head, rest = path[0], path[1:]
    children = list(tree[1:])
    children[head] = replace(children[head], rest, new)
    return (tree[0], *children)


def to_sexpr(tree: Tree) -> str:
    """The s-expression the converter reads: ``(vAdd unitVector doubleVector)``."""
    if is_terminal(tree):
        return tree
    return "(" + " ".join([tree[0], *(to_sexpr(child) for child in tree[1:])]) + ")"


def parse(text: str) -> Tree:
    """Parse an s-expression written by :func:`to_sexpr` (redundant parentheses allowed)."""
    tokens = _TOKEN.findall(text)
    tree, end = _parse_at(tokens, 0, text)
    if end != len(tokens):
        raise GPError(f"expected the end of the s-expression, found {tokens[end]!r} in {text!r}")
    return tree


def _parse_at(tokens: list[str], at: int, text: str) -> tuple[Tree, int]:
    if at >= len(tokens):
        raise GPError(f"expected a primitive or '(', found the end of {text!r}")
    token = tokens[at]
    if token == ")":
        raise GPError(f"expected a primitive or '(', found ')' in {text!r}")
    if token != "(":
        return _terminal(token, text), at + 1
    if at + 1 < len(tokens) and _is_expression_start(tokens[at + 1]):  # redundant parentheses
        tree, end = _parse_at(tokens, at + 1, text)
    else:
        tree, end = _function_at(tokens, at + 1, text)
    if end >= len(tokens) or tokens[end] != ")":
        raise GPError(f"expected ')' to close the expression in {text!r}")
    return tree, end + 1


def _is_expression_start(token: str) -> bool:
    return token == "(" or (token in PRIMITIVES and PRIMITIVES[token].is_terminal)


def _function_at(tokens: list[str], at: int, text: str) -> tuple[Tree, int]:
    name = tokens[at] if at < len(tokens) else "the end"
    primitive = PRIMITIVES.get(name)
    if primitive is None or primitive.is_terminal:
        raise GPError(f"expected a function name after '(', found {name!r} in {text!r}")
    children = []
    at += 1
    for _ in range(primitive.arity):
        child, at = _parse_at(tokens, at, text)
        children.append(child)
    return (name, *children), at


def _terminal(token: str, text: str) -> str:
    primitive = PRIMITIVES.get(token)
    if primitive is None or not primitive.is_terminal:
        raise GPError(f"expected a terminal, found {token!r} in {text!r}")
    return token
