"""The converter's one exception base, and how its messages point at the source."""

from __future__ import annotations

# Characters of the offending line shown either side of the caret, as lark's get_context.
CONTEXT_SPAN = 40


class ConvertError(Exception):
    """Input that is not a program over the primitive set.

    ``str()`` gives ``SOURCE:LINE:COL: WHAT`` and, when the source text is known, the
    offending line with a caret under the spot.
    """

    def __init__(
        self, what: str, source: str = "<string>", line: int = 0, column: int = 0, text: str = ""
    ) -> None:
        self.what = what
        self.source = source
        self.line = line
        self.column = column
        self.context = caret_context(text, line, column) if line else ""
        super().__init__(self._render())

    def _render(self) -> str:
        where = f"{self.source}:{self.line}:{self.column}" if self.line else self.source
        message = f"{where}: {self.what}"
        return f"{message}\n{self.context}" if self.context else message


def caret_context(text: str, line: int, column: int) -> str:
    """The text's ``line`` (clipped around ``column``) and a caret under ``column``."""
    lines = text.split("\n")  # as Lark counts lines: splitlines() also splits at \f, \x1c, ...
    if not 1 <= line <= len(lines):
        return ""
    row = lines[line - 1].rstrip("\r")
    start = max(column - 1 - CONTEXT_SPAN, 0)
    before = row[start : column - 1].expandtabs()
    after = row[column - 1 : column - 1 + CONTEXT_SPAN]
    return f"{before}{after}\n{' ' * len(before)}^"


def line_and_column(text: str, pos: int) -> tuple[int, int]:
    """1-based line and column of the character offset ``pos`` of ``text``."""
    line = text.count("\n", 0, pos) + 1
    column = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return line, column
