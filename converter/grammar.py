"""The Lark parser for a primitive set: grammar.lark with the set's names filled in.

The parser is LALR, which Lark runs without recursion, and builds :class:`Node` trees
directly (a Transformer given to the parser), so input of any depth parses.
"""

from __future__ import annotations

import functools
import importlib.resources
import re
from collections.abc import Iterable, Iterator, Mapping

from lark import Lark, Token, Transformer
from lark.lark import PostLex

from converter.tree import Node
from primitives import PRIMITIVES, Primitive


class ArityError(Exception):
    """A call with the wrong number of arguments, at (line, column); see parsing.py."""

    def __init__(self, what: str, line: int, column: int) -> None:
        super().__init__(what)
        self.what, self.line, self.column = what, line, column


class TreeBuilder(Transformer):
    """Callbacks named after grammar.lark's rules; checks each call's arity."""

    def __init__(self, arities: Mapping[str, int]) -> None:
        super().__init__()
        self.arities = arities

    def start(self, children: list[Node]) -> Node:
        return children[0]

    def nested(self, children: list) -> Node:
        return children[1]  # LPAR expression RPAR: the parentheses are redundant

    def terminal(self, children: list[Token]) -> Node:
        (name,) = children
        return Node(str(name), (), name.line or 0, name.column or 0)

    def call(self, children: list) -> Node:
        name, *args, rpar = children[1:]
        _check_arity(str(name), self.arities[str(name)], args, rpar)
        return Node(str(name), tuple(args), name.line, name.column)


class KeepUnknownWords(PostLex):
    """Keeps grammar.lark's UNKNOWN terminal in the lexer although no rule uses it."""

    always_accept = ("UNKNOWN",)

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        return stream


def _plural(count: int) -> str:
    return f"{count} argument" + ("" if count == 1 else "s")


def _check_arity(name: str, arity: int, args: list[Node], rpar: Token) -> None:
    takes = f"{name} takes {_plural(arity)}, got {len(args)}"
    if len(args) < arity:
        what = f"{takes}: expected another argument, got ')'"
        raise ArityError(what, rpar.line or 0, rpar.column or 0)
    if len(args) > arity:
        extra = args[arity]
        what = f"{takes}: expected ')', got argument {arity + 1} ({extra.name})"
        raise ArityError(what, extra.line, extra.column)


def _alternation(names: Iterable[str]) -> str:
    names = sorted(names, key=lambda n: (-len(n), n))  # longest first, for clarity only
    if not names or not all(n.isidentifier() for n in names):
        raise ValueError(f"primitive names must be Python identifiers, got {names!r}")
    return "|".join(re.escape(n) for n in names)


def grammar_text(primitives: Mapping[str, Primitive]) -> str:
    """grammar.lark with FUNCTION and TERMINAL matching exactly the set's names."""
    template = importlib.resources.files("converter").joinpath("grammar.lark").read_text()
    functions = _alternation(n for n, p in primitives.items() if not p.is_terminal)
    terminals = _alternation(n for n, p in primitives.items() if p.is_terminal)
    return template.replace("@FUNCTION_NAMES@", functions).replace("@TERMINAL_NAMES@", terminals)


def build_parser(primitives: Mapping[str, Primitive] = PRIMITIVES) -> Lark:
    """An LALR parser that accepts exactly the programs over ``primitives``."""
    return _cached_parser(tuple(primitives.values()))


@functools.lru_cache(maxsize=8)
def _cached_parser(primitives: tuple[Primitive, ...]) -> Lark:
    by_name = {p.name: p for p in primitives}
    arities = {name: p.arity for name, p in by_name.items()}
    builder = TreeBuilder(arities)
    return Lark(
        grammar_text(by_name), parser="lalr", transformer=builder, postlex=KeepUnknownWords()
    )
