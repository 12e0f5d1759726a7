"""How many workers a command uses: the number asked for, or else one per core.

>>> worker_count(3)
3
"""

from __future__ import annotations

import os


def worker_count(workers: int | None = None) -> int:
    """``workers`` when given and positive; for None or 0 the number of cores (at least 1)."""
    if workers is not None and workers < 0:
        raise ValueError(f"workers: expected 0 (one per core) or more, got {workers}")
    return workers or os.cpu_count() or 1
