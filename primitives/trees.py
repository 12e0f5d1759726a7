"""Program trees over the primitive set, as nested tuples, and their s-expressions.

A terminal is its name; a function node is ``(name, *arguments)``. Tuples are immutable and
hashable: a subtree can be shared between trees, and a population checked for duplicates
with a set. Nothing here recurses, so a tree of any depth (the converter accepts a chain of
10,000 nested calls) is measured and written. The GP engine breeds these trees; the
converter measures and writes its parsed programs through :func:`from_nodes`.

>>> tree = parse("(vAdd unitVector ((vSub doubleVector myCurVelocity)))")
>>> depth(tree), size(tree), to_sexpr(tree)
(3, 5, '(vAdd unitVector (vSub doubleVector myCurVelocity))')
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from typing import Any, TypeGuard

from primitives.table import PRIMITIVES

Tree = str | tuple

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


def is_terminal(tree: Tree) -> TypeGuard[str]:
    return isinstance(tree, str)


def depth(tree: Tree) -> int:
    """Depth counted in nodes: a lone terminal has depth 1 (ECJ's convention)."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        if not is_terminal(node):
            stack.extend((child, level + 1) for child in node[1:])
    return deepest


def size(tree: Tree) -> int:
    """Number of nodes."""
    count, stack = 0, [tree]
    while stack:
        node = stack.pop()
        count += 1
        if not is_terminal(node):
            stack.extend(node[1:])
    return count


def to_sexpr(tree: Tree) -> str:
    """The one-line s-expression, without redundant parentheses."""
    parts: list[str] = []
    stack: list[Any] = [tree]
    while stack:
        item = stack.pop()
        if isinstance(item, _Close):
            parts.append(")")
        elif is_terminal(item):
            parts.append(" " + item)
        else:
            parts.append(" (" + item[0])
            stack.append(_CLOSE)
            stack.extend(reversed(item[1:]))
    return "".join(parts)[1:]


def from_nodes(root: Any, name: Callable[[Any], str], args: Callable[[Any], Iterable]) -> Tree:
    """Any tree of nodes (the converter's) as a nested tuple, given how to read a node."""
    built: dict[int, Tree] = {}
    stack = [(root, False)]
    while stack:
        node, ready = stack.pop()
        children = tuple(args(node))
        if not children:
            built[id(node)] = name(node)
        elif ready:
            built[id(node)] = (name(node), *(built[id(c)] for c in children))
        else:
            stack.append((node, True))
            stack.extend((c, False) for c in children)
    return built[id(root)]


def parse(text: str, error: type[Exception] = ValueError) -> Tree:
    """An s-expression over the primitive set (redundant parentheses allowed); ``error``
    (with what was expected and what came) for anything else."""
    tokens = _TOKEN.findall(text)
    stack: list[list] = []  # open function nodes: [name, arity, children]
    parens: list[bool] = []  # each open "(": does a function node belong to it?
    result: list[Tree] = []
    at = 0
    while at < len(tokens):
        token, at = tokens[at], at + 1
        if result and not parens:
            raise error(f"expected the end of the s-expression, found {token!r} in {text!r}")
        if token == "(":
            at = _open(tokens, at, stack, parens, text, error)
        elif token == ")":
            _close(stack, parens, result, text, error)
        else:
            _value(_terminal(token, text, error), stack, result, text, error)
    if parens:
        raise error(f"expected ')' to close the expression, found the end of {text!r}")
    if not result:
        raise error(f"expected a primitive or '(', found the end of {text!r}")
    return result[0]


def _open(tokens: list, at: int, stack: list, parens: list, text: str, error: type) -> int:
    following: str = tokens[at] if at < len(tokens) else "("
    named = _is_function(following)
    if following not in "()" and not named and following not in PRIMITIVES:
        raise error(f"expected a function name after '(', found {following!r} in {text!r}")
    parens.append(named)
    if named:
        stack.append([following, PRIMITIVES[following].arity, []])
        return at + 1
    return at


def _close(stack: list, parens: list, result: list, text: str, error: type[Exception]) -> None:
    if not parens:
        raise error(f"expected a primitive or '(', found ')' in {text!r}")
    if parens.pop():
        name, arity, children = stack.pop()
        if len(children) != arity:
            raise error(f"{name} takes {arity} arguments, got {len(children)} in {text!r}")
        _value((name, *children), stack, result, text, error)


def _value(tree: Tree, stack: list, result: list, text: str, error: type[Exception]) -> None:
    if stack:
        name, arity, children = stack[-1]
        if len(children) == arity:
            raise error(f"{name} takes {arity} arguments: expected ')', got more in {text!r}")
        children.append(tree)
    else:
        result.append(tree)


def _is_function(token: str) -> bool:
    return token in PRIMITIVES and not PRIMITIVES[token].is_terminal


def _terminal(token: str, text: str, error: type[Exception]) -> str:
    primitive = PRIMITIVES.get(token)
    if primitive is None or not primitive.is_terminal:
        raise error(f"expected a terminal, found {token!r} in {text!r}")
    return token


class _Close:
    """A marker on the writing stack: the closing parenthesis of a function node."""


_CLOSE = _Close()
