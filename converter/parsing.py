"""Text to tree: ECJ's printed form unwrapped, Lark's errors turned into ConvertError."""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping
from typing import cast

from lark import Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from converter.errors import ConvertError, line_and_column
from converter.grammar import ArityError, build_parser
from converter.tree import Node
from primitives import PRIMITIVES, Primitive
from primitives.individual import TreeHeaderError, blanked, tree_spans, unix_lines

# How the grammar's token types read in a message, in the order they are listed.
TOKEN_WORDS = {
    "LPAR": "'('",
    "RPAR": "')'",
    "FUNCTION": "a function name",
    "TERMINAL": "a terminal name",
    "$END": "end of input",
}


def parse(
    text: str, source: str = "<string>", primitives: Mapping[str, Primitive] = PRIMITIVES
) -> Node:
    """The program in ``text`` (plain or ECJ's printed form); ConvertError if it is none,
    or if ``text`` holds several trees (:func:`parse_trees`).

    >>> parse("((vAdd unitVector (doubleVector)))").args
    (Node(name='unitVector', args=()), Node(name='doubleVector', args=()))
    """
    roots = parse_trees(text, source, primitives)
    if len(roots) > 1:
        raise ConvertError(f"expected one tree, got {len(roots)}", source)
    return roots[0]


def parse_trees(
    text: str, source: str = "<string>", primitives: Mapping[str, Primitive] = PRIMITIVES
) -> list[Node]:
    """Every tree of the individual in ``text``: a plain s-expression is one; ECJ's
    printed form has one after each line ``Tree i:`` (primitives.individual), whatever
    ends its lines (``\\r\\n`` or ``\\r`` too: errors are placed in the text as unix_lines
    gives it, the same lines and columns)."""
    text = unix_lines(text)
    try:
        spans = tree_spans(text)
    except TreeHeaderError as exc:
        line, column = line_and_column(text, exc.offset)
        raise ConvertError(str(exc), source, line, column, text) from None
    sections = [blanked(text, start, end) for start, end in spans]
    if len(sections) == 1:
        return [_parse_one(sections[0], text, source, primitives, "")]
    return [  # an error is placed in the text up to the tree's end
        _parse_one(section, text[:end], source, primitives, f"Tree {i}: ")
        for i, (section, (_, end)) in enumerate(zip(sections, spans, strict=True))
    ]


def _parse_one(
    section: str, shown: str, source: str, primitives: Mapping[str, Primitive], tree: str
) -> Node:
    """One tree's text (blanked around it); errors placed in ``shown``, named ``tree``."""
    try:
        parsed = build_parser(primitives).parse(section)
        return cast(Node, parsed)  # the parser's transformer (grammar.TreeBuilder) builds Nodes
    except ArityError as exc:
        raise ConvertError(tree + exc.what, source, exc.line, exc.column, shown) from None
    except UnexpectedInput as exc:
        line, column, what = _describe(exc, shown, primitives)
        raise ConvertError(tree + what, source, line, column, shown) from None


def _expected(types: set[str]) -> str:
    words = [word for name, word in TOKEN_WORDS.items() if name in types] or ["nothing"]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _describe(
    exc: UnexpectedInput, text: str, primitives: Mapping[str, Primitive]
) -> tuple[int, int, str]:
    """Line, column and "expected ..., got ..." for one of Lark's errors."""
    if isinstance(exc, UnexpectedCharacters):
        # grammar.lark's UNKNOWN makes this unlikely; kept for a grammar that lacks it.
        at = exc.pos_in_stream or 0
        match = re.match(r"[^\s()]+", text[at:])
        word = match.group() if match else text[at : at + 1]
        what = f"expected {_expected(exc.allowed)}, got {_shown(word)}, which is not a primitive"
        return exc.line, exc.column, what + _suggestion(word, primitives)
    assert isinstance(exc, UnexpectedToken)
    # `accepts` (lark's, which runs the pending reductions) is exact where `expected` is not.
    accepts = _within_arity(exc, exc.accepts or exc.expected, primitives)
    expected = f"expected {_expected(accepts)}"
    token = exc.token
    if token.type == "$END":
        line, column = line_and_column(text, len(text.rstrip()))
        return line, column, f"{expected}, got end of input"
    return token.line, token.column, f"{expected}, got {_got(token, primitives)}"


def _within_arity(
    exc: UnexpectedToken, accepts: set[str], primitives: Mapping[str, Primitive]
) -> set[str]:
    """What may come next, knowing the arity of the call the error is in: the grammar takes
    any number of arguments (TreeBuilder checks the count), so inside ``(vAdd a b`` it
    accepts another one, though only ')' can come. The call is read off the parser's
    stack: its function's token, then its arguments so far."""
    parser = getattr(exc, "interactive_parser", None)
    stack = list(parser.parser_state.value_stack) if parser is not None else []
    arguments = 0
    for item in reversed(stack):
        if isinstance(item, Token) and item.type == "FUNCTION":
            arity = primitives[str(item)].arity if str(item) in primitives else None
            if arity is None or "RPAR" not in accepts:
                return accepts
            return {"RPAR"} if arguments >= arity else accepts - {"RPAR"}
        if isinstance(item, Token) and item.type != "TERMINAL":
            return accepts  # a parenthesis: the innermost open call has not begun
        arguments += len(item.children) if isinstance(item, Tree) else 1  # expression+ so far
    return accepts


def _got(token: Token, primitives: Mapping[str, Primitive]) -> str:
    """How the unexpected token reads: a function, a terminal, a parenthesis, or no primitive."""
    word = str(token)
    if word in primitives:  # the lexer of this parser state may have seen it as UNKNOWN
        return ("terminal " if primitives[word].is_terminal else "function ") + repr(word)
    if token.type == "UNKNOWN":
        return f"{_shown(word)}, which is not a primitive" + _suggestion(word, primitives)
    return _shown(word)


SHOWN = 40  # characters of an unexpected word that a message repeats


def _shown(word: str) -> str:
    """The word as a message quotes it: clipped, so that a 5 MB token is not echoed whole."""
    if len(word) <= SHOWN:
        return repr(word)
    return f"{word[:SHOWN]!r}… ({len(word):,} characters)"


def _suggestion(word: str, primitives: Mapping[str, Primitive]) -> str:
    if len(word) > 2 * SHOWN:  # no primitive name is near it (and difflib would take long)
        return ""
    close = difflib.get_close_matches(word, primitives, n=1, cutoff=0.75)
    return f"; did you mean {close[0]!r}?" if close else ""
