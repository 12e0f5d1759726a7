"""A fixed piece of work timed beside every benchmark: the machine is shared and noisy, so
each figure is quoted with this yardstick measured in the same run (a figure that moves
with the yardstick moved with the machine)."""

from __future__ import annotations

import statistics
import time

import numpy as np


def yardstick(repeats: int = 7) -> float:
    """Median seconds of a fixed mix of Python loops and small numpy calls (≈ 0.006 s on
    a quiet machine)."""
    rng = np.random.default_rng(0)
    a = rng.normal(size=(100, 3))
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        total = 0.0
        for _ in range(3000):
            total += float(np.einsum("ij,ij->", a, a)) + sum(range(50))
        times.append(time.perf_counter() - start)
    return statistics.median(times)
