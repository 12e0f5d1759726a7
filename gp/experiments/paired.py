"""Arms that share seeds compared paired by seed: run r of every arm starts from the same
initial population, so each arm's figure for seed s is paired with the reference arm's.

For each arm: the two-sided Wilcoxon signed-rank test of its figures against the
reference's, seed by seed, Holm-corrected over the arms; the paired A12 (the share of
seeds where the arm's figure is the higher: for a fitness, below 0.5 the arm wins); and
the design's reach, the fewest seeds of n that must favour one arm for the exact test to
be significant after Holm (:func:`gp.experiments.stats.detectable_pairs`), so that a "not
shown" is read beside what the design could have shown.

>>> reference = {s: float(s) for s in range(8)}
>>> row = paired_against(reference, {"b": {s: s - 1.0 for s in range(8)}})[0]
>>> row.pairs, row.better_in, row.median_difference, row.a12, round(row.p, 4), row.detectable
(8, 8, -1.0, 0.0, 0.0078, 8)
>>> paired_against(reference, {"c": {0: 5.0, 1: 0.0}})[0].p is None  # 2 pairs: untestable
True
>>> FEWEST_PAIRS  # the pairs below which an arm is not tested, at 5 %
6
"""

from __future__ import annotations

import itertools
import statistics
from dataclasses import dataclass

from gp.experiments.effects import holm
from gp.experiments.stats import detectable_pairs, paired_a12, wilcoxon_signed_rank


@dataclass(frozen=True)
class Paired:
    """One arm against the reference over the seeds both have."""

    arm: str
    pairs: int
    better_in: int  # seeds where the arm's figure is the lower (better, for a fitness)
    median_difference: float  # of arm − reference
    a12: float  # paired A12: the share of seeds where the arm's figure is the higher
    p: float | None  # Wilcoxon signed-rank, two-sided; None: too few pairs to test
    p_holm: float | None  # Holm over the arms tested
    detectable: int | None  # the fewest seeds of ``pairs`` a significant result needs


def paired_against(reference: dict[int, float], arms: dict[str, dict[int, float]]) -> list[Paired]:
    """Each arm (its figure by seed) against ``reference`` (by seed), paired by seed. An
    arm with too few pairs for any result to be significant (fewer than FEWEST_PAIRS, 6
    at 5 %) is described but not tested, and does not count in Holm's family."""
    pairs = {name: sorted(s for s in figures if s in reference) for name, figures in arms.items()}
    tested = [name for name, seeds in pairs.items() if _testable(len(seeds))]
    p = {name: wilcoxon_signed_rank(*_paired(arms[name], reference, pairs[name])).p
         for name in tested}  # fmt: skip
    p_holm = dict(zip(tested, holm([p[name] for name in tested]), strict=True))
    found = []
    for name, seeds in pairs.items():
        a, b = _paired(arms[name], reference, seeds)
        differences = [x - y for x, y in zip(a, b, strict=True)]
        found.append(Paired(
            arm=name, pairs=len(seeds), better_in=sum(d < 0 for d in differences),
            median_difference=statistics.median(differences) if differences else 0.0,
            a12=paired_a12(a, b) if seeds else 0.5, p=p.get(name), p_holm=p_holm.get(name),
            detectable=detectable_pairs(len(seeds), len(tested)) if name in p else None,
        ))  # fmt: skip
    return found


def _testable(n: int) -> bool:
    return n >= 1 and detectable_pairs(n) is not None


# the fewest pairs an arm is tested with: below, even every pair favouring one arm would
# not be significant (2 / 2ⁿ ≥ 5 %)
FEWEST_PAIRS = next(n for n in itertools.count(1) if _testable(n))


def _paired(
    figures: dict[int, float], reference: dict[int, float], seeds: list[int]
) -> tuple[list[float], list[float]]:
    return [figures[s] for s in seeds], [reference[s] for s in seeds]
