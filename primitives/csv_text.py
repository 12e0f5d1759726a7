"""CSV text as every table of the project writes it: floats in full precision (``repr``, an
exact round trip), ``None`` as an empty cell, booleans as yes/no.

>>> print(csv_text(["a", "b"], [{"a": 0.1, "b": None}]), end="")
a,b
0.1,
>>> csv_line([1, 2.5, "x,y"])
'1,2.5,"x,y"\\r\\n'
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence


def csv_text(fieldnames: Sequence[str], rows: Iterable[dict]) -> str:
    """A header and ``rows``, each a dict of the ``fieldnames``."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fieldnames, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: cell(row[k]) for k in fieldnames})
    return buffer.getvalue()


def csv_line(cells: Sequence[object]) -> str:
    """One row to append to a CSV file (the csv module's own line end, as before)."""
    buffer = io.StringIO()
    csv.writer(buffer).writerow([cell(c) for c in cells])
    return buffer.getvalue()


def cell(value: object) -> object:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    return repr(value) if isinstance(value, float) else value
