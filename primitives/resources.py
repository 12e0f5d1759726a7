"""What the machine can hold: a job's memory is checked before anything is allocated.

>>> available_memory() > 0
True
>>> size(3 * 2**30)
'3.0 GiB'
"""

from __future__ import annotations

import os


def available_memory() -> int:
    """Bytes of memory available to a new allocation: Linux's MemAvailable, else the free
    physical pages, else (unknown) a terabyte."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, AttributeError):
        return 2**40


def size(n_bytes: float) -> str:
    """``n_bytes`` for a message: KiB, MiB, GiB or TiB with one decimal."""
    for unit in ("KiB", "MiB", "GiB", "TiB"):
        n_bytes /= 1024
        if n_bytes < 1024 or unit == "TiB":
            return f"{n_bytes:.1f} {unit}"
    raise AssertionError("unreachable")
