"""A matplotlib figure as PNG bytes that compare equal across installs: the one PNG writer
of the project (run plots, comparison charts, the simulator's pictures)."""

from __future__ import annotations

import io
from typing import Any

# No "Software" entry: it carries matplotlib's version, and two installs would differ.
_METADATA: dict[str, str | None] = {"Software": None}


def png_bytes(figure: Any, title: str | None = None) -> bytes:
    """``figure`` (a matplotlib Figure) saved as PNG, with ``title`` in its metadata."""
    buffer = io.BytesIO()
    metadata = _METADATA if title is None else {**_METADATA, "Title": title}
    figure.savefig(buffer, format="png", metadata=metadata)
    return buffer.getvalue()
