"""An individual's file, the contract between gp and convert: its trees as text.

One tree is its bare s-expression (every file written before multi-tree individuals, and
byte-identical to them); K trees are ECJ's printed form of a multi-tree individual, a line
``Tree i:`` before each tree's s-expression, i = 0 … K − 1 in order. Anything before
``Tree 0:`` (ECJ's "Evaluated:" and "Fitness:" lines) is not part of the program.

>>> text = individual_text(["unitVector", ("vAdd", "unitVector", "doubleVector")])
>>> print(text, end="")
Tree 0:
unitVector
Tree 1:
(vAdd unitVector doubleVector)
>>> [section.strip() for section in tree_sections(text)]
['unitVector', '(vAdd unitVector doubleVector)']
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from primitives.trees import Tree, parse, to_sexpr

TREE_HEADER = re.compile(r"^[ \t]*Tree (\d+):[ \t]*$", re.MULTILINE)
MAX_TREES = 64  # far more roles than a swarm of the thesis's size has use for


def individual_text(trees: Sequence[Tree]) -> str:
    """The file of an individual of ``trees`` (one or more), ending in a newline."""
    if len(trees) == 1:
        return to_sexpr(trees[0]) + "\n"
    return "".join(f"Tree {i}:\n{to_sexpr(tree)}\n" for i, tree in enumerate(trees))


class TreeHeaderError(ValueError):
    """Tree headers out of order (or too many), at character ``offset`` of the text."""

    def __init__(self, what: str, offset: int) -> None:
        super().__init__(what)
        self.offset = offset


def unix_lines(text: str) -> str:
    """``text`` with every line ending in ``\\n``: a Windows editor's ``\\r\\n`` and an old
    Mac's ``\\r`` too, so that a header is a line of its own whatever ends it (a file read
    as text has them translated; standard input and a caller's string do not).

    >>> unix_lines("Tree 0:\\r\\nunitVector\\rTree 1:")
    'Tree 0:\\nunitVector\\nTree 1:'
    """
    return text.replace("\r\n", "\n").replace("\r", "\n")


def tree_spans(text: str) -> list[tuple[int, int]]:
    """Where each tree's text starts and ends in ``text`` (after its header); the whole
    text for a bare s-expression. TreeHeaderError for headers out of order."""
    headers = list(TREE_HEADER.finditer(text))
    if not headers:
        return [(0, len(text))]
    numbers = [int(h.group(1)) for h in headers]
    for i, (header, number) in enumerate(zip(headers, numbers, strict=True)):
        if number != i:
            got = ", ".join(f"Tree {n}:" for n in numbers[: i + 1])
            what = f"expected tree headers Tree 0:, Tree 1:, … in order, got {got}"
            raise TreeHeaderError(
                what, header.start() + len(header.group()) - len(header.group().lstrip())
            )
        if i == MAX_TREES:
            raise TreeHeaderError(
                f"expected at most {MAX_TREES} trees, got {len(numbers)}", header.start()
            )
    ends = [h.start() for h in headers[1:]] + [len(text)]
    return [(h.end(), end) for h, end in zip(headers, ends, strict=True)]


def tree_sections(text: str) -> list[str]:
    """Each tree's text with everything else blanked (newlines kept), so that a parser's
    line and column are those of the whole file (:func:`tree_spans`)."""
    return [blanked(text, start, end) for start, end in tree_spans(text)]


def parse_individual(text: str, error: type[Exception] = ValueError) -> tuple[Tree, ...]:
    """The trees of an individual's file (primitives.trees.parse for each); ``error``
    for anything else."""
    try:
        sections = tree_sections(unix_lines(text))
    except TreeHeaderError as exc:
        raise error(str(exc)) from None
    return tuple(parse(section, error) for section in sections)


def blanked(text: str, start: int, end: int) -> str:
    """``text`` with every character outside [start, end) but the newlines a space."""
    keep = text[start:end]
    return re.sub(r"[^\n]", " ", text[:start]) + keep + re.sub(r"[^\n]", " ", text[end:])
