"""The statistics the field expects beside the thesis's Welch test (Arcuri and Briand, 2011):
the Mann–Whitney U test (no normality assumed), the Vargha–Delaney A12 effect size, and
Holm's step-down correction of the p-values of a family of tests.

A12 of samples A and B is the probability that a value drawn from A exceeds one drawn
from B, ties counting half: 0.5 is no effect, 1 (or 0) is A always above (below) B.

>>> a12([1, 2, 3], [1, 2, 3])
0.5
>>> a12([4, 5], [1, 2])
1.0
>>> [round(p, 3) for p in holm([0.01, 0.04, 0.03])]
[0.03, 0.06, 0.06]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

# Vargha and Delaney's thresholds on |A12 − 0.5|: negligible, small, medium, large.
MAGNITUDES = ((0.06, "negligible"), (0.14, "small"), (0.21, "medium"), (math.inf, "large"))


@dataclass(frozen=True)
class MannWhitney:
    u: float  # U of the first sample
    p: float  # two-sided


def mann_whitney(a: Sequence[float], b: Sequence[float]) -> MannWhitney:
    """The two-sided Mann–Whitney U test (scipy; the exact test for small samples without
    ties, else the normal approximation with tie and continuity corrections). Two samples
    of one and the same constant value differ in nothing: p = 1."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if np.ptp(np.concatenate([x, y])) == 0:
        return MannWhitney(u=x.size * y.size / 2, p=1.0)
    from scipy import stats as scipy_stats  # 0.6 s to import: only to test

    result = scipy_stats.mannwhitneyu(x, y, alternative="two-sided")
    return MannWhitney(u=float(result.statistic), p=float(result.pvalue))


def a12(a: Sequence[float], b: Sequence[float]) -> float:
    """Vargha–Delaney A12: P(A > B) + P(A = B) / 2, from the ranks of the pooled samples."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.size == 0 or y.size == 0:
        raise ValueError(f"a12: expected two non-empty samples, got {x.size} and {y.size}")
    from scipy import stats as scipy_stats  # 0.6 s to import: only to test

    ranks = scipy_stats.rankdata(np.concatenate([x, y]))
    rank_sum = float(ranks[: x.size].sum())
    return (rank_sum / x.size - (x.size + 1) / 2) / y.size


def magnitude(effect: float) -> str:
    """Vargha and Delaney's name for the size of an A12 effect."""
    distance = abs(effect - 0.5)
    return next(name for limit, name in MAGNITUDES if distance < limit)


def holm(p_values: Sequence[float]) -> list[float]:
    """Holm's adjusted p-values, in the order given: the i-th smallest times (m − i + 1),
    made non-decreasing along that order and capped at 1. A test is significant at level
    α after the correction when its adjusted p is below α."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted
