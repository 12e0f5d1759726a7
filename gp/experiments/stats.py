"""Statistics of a controller comparison (docs/model.md §10; the thesis's Tables 11, 12 and
Appendix F).

Variances and standard deviations are *sample* statistics (ddof = 1, dividing by n − 1),
as in the thesis's Appendix F. Differences between two controllers are judged by the
Smith–Satterthwaite (Welch) two-sample t-test, which does not assume equal variances.

Two arms flown on the same trials (common random numbers: trial k of both starts from the
same seed) are paired samples: :func:`wilcoxon_signed_rank` tests them, :func:`paired_a12`
sizes the difference, and :func:`detectable_pairs` says how lopsided the pairs must be
before a design of n pairs and m comparisons can call a difference significant.

>>> describe([1.0, 2.0, 3.0]).variance
1.0
"""

from __future__ import annotations

import math
import statistics
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np

from gp.experiments.compare import Comparison, Configuration, Trial
from gp.experiments.effects import a12, holm, magnitude, mann_whitney

# The per-trial measures a comparison reports, with the names used in reports.
MEASURES: dict[str, str] = {
    "fitness": "fitness",
    "targets_reached": "targets reached",
    "crashes": "crashes",
    "target_dist": "target distance D",
    "center_dist": "centre distance C",
    "fuel": "fuel Σ‖a‖·dt",
    "completion_time": "completion time",
    "within_target": "share of the time within the target radius",
    "coverage": "share of cells seen",
    "unseen": "unseen U",
    "away": "time off the target A",
    "raiders_fitness": "raiders' fitness F_A",
    "guards_fitness": "guards' fitness F_B",
    "strikes": "strikes S",
    "interceptions": "interceptions I",
}
# a guard mission's (docs/model.md §7): each team's fitness, S and I
TEAM_MEASURES = ("raiders_fitness", "guards_fitness", "strikes", "interceptions")
# the measures issue 21 added, and the guard mission's: a configuration reports them when
# every one of its trials has them (trials recorded before, such as a committed example's,
# do not; a map of another mission has no teams)
LATER_MEASURES = (
    "fuel", "completion_time", "within_target", "coverage", "unseen", "away", *TEAM_MEASURES,
)  # fmt: skip


def measures_of(trials: Iterable[Trial]) -> list[str]:
    """The measures every one of ``trials`` reports, in MEASURES' order (give one
    configuration's trials: a guard map's have measures no other map has)."""
    trials = list(trials)
    return [
        m
        for m in MEASURES
        if m not in LATER_MEASURES or all(getattr(t, m) is not None for t in trials)
    ]


def measures_in(rows: Iterable[dict]) -> dict[str, str]:
    """The measures of a comparison's descriptive or test rows, with their titles."""
    present = {r["measure"] for r in rows}
    return {m: title for m, title in MEASURES.items() if m in present}


HIGHER_IS_BETTER = {"targets_reached", "within_target", "coverage"}  # else lower is better
# good for one team and bad for the other: a verdict says which controller's is higher
NEITHER_BETTER = {"strikes", "interceptions"}

# docs/model.md §7: mean fitness normalised to the baseline's 20 vehicles, path length and 4
# targets.
BASELINE_VEHICLES = 20
BASELINE_PATH_LENGTH = 115.58
BASELINE_TARGETS = 4

ALPHA = 0.05  # significance level of the verdicts: 95 % confidence


@dataclass(frozen=True)
class Description:
    """Descriptive statistics of one sample; variance and std are sample ones (ddof = 1)."""

    n: int
    mean: float
    median: float
    min: float
    max: float
    variance: float
    std: float


@dataclass(frozen=True)
class Welch:
    """A Welch t-test of two samples: t, Welch–Satterthwaite degrees of freedom, p."""

    t: float
    df: float
    p: float

    @property
    def significant(self) -> bool:
        """True when the means differ at the 95 % level (p < 0.05)."""
        return bool(self.p < ALPHA)


def describe(values: Sequence[float]) -> Description:
    """Mean, median, extremes and sample variance / std (nan for fewer than 2 values)."""
    sample = np.asarray(values, dtype=float)
    if sample.size == 0:
        raise ValueError("describe: expected at least one value, got an empty sample")
    variance = float(np.var(sample, ddof=1)) if sample.size > 1 else math.nan
    return Description(
        n=int(sample.size),
        mean=float(np.mean(sample)),
        median=float(np.median(sample)),
        min=float(np.min(sample)),
        max=float(np.max(sample)),
        variance=variance,
        std=math.sqrt(variance) if not math.isnan(variance) else math.nan,
    )


def welch(a: Sequence[float], b: Sequence[float]) -> Welch:
    """The Welch t-test of ``a`` against ``b`` (scipy), with constant samples handled.

    Two constant samples (e.g. no crashes at all for either controller) have no spread to
    judge by: equal means give t = 0, p = 1; different means give t = ±inf, p = 0. Their
    degrees of freedom are undefined (nan).
    """
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.size < 2 or y.size < 2:
        raise ValueError(f"welch: expected two samples of 2 or more, got {x.size} and {y.size}")
    if np.ptp(x) == 0 and np.ptp(y) == 0:
        return _constant_samples(float(x[0]), float(y[0]))
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        # Nearly constant samples make scipy warn of precision loss; the result stands.
        warnings.simplefilter("ignore", RuntimeWarning)
        from scipy import stats as scipy_stats  # 0.6 s to import: only to test

        result = scipy_stats.ttest_ind(x, y, equal_var=False)
    return Welch(t=float(result.statistic), df=float(result.df), p=float(result.pvalue))


def beats(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether fitness ``a`` (lower is better) beats ``b`` as the studies count it: a lower
    mean, and Welch's test shows the difference (p < ALPHA)."""
    return statistics.fmean(a) < statistics.fmean(b) and welch(a, b).significant


def _constant_samples(mean_a: float, mean_b: float) -> Welch:
    if mean_a == mean_b:
        return Welch(t=0.0, df=math.nan, p=1.0)
    return Welch(t=math.copysign(math.inf, mean_a - mean_b), df=math.nan, p=0.0)


# Paired samples: a[i] and b[i] were flown on the same trial (the same seed).


@dataclass(frozen=True)
class Wilcoxon:
    """A two-sided Wilcoxon signed-rank test of paired samples."""

    statistic: float  # min(W+, W−): the smaller rank sum of one sign (scipy's two-sided)
    p: float  # two-sided
    pairs: int  # n, every pair given
    differing: int  # the pairs whose difference is not 0: those ranked


def wilcoxon_signed_rank(a: Sequence[float], b: Sequence[float]) -> Wilcoxon:
    """The two-sided Wilcoxon signed-rank test of the differences a[i] − b[i] (scipy).

    Pairs with no difference are dropped before ranking (Wilcoxon's own treatment); tied
    |differences| share their mean rank. scipy's p: the exact null distribution for n ≤ 50
    pairs without ties or zero differences, an exact permutation of the signs for n ≤ 13
    with them, else the normal approximation (tie-corrected, no continuity correction).
    No pair differing (e.g. no crashes for either arm) is no evidence of a difference:
    statistic 0, p = 1.
    """
    x, y = _pairs("wilcoxon_signed_rank", a, b, least=2)
    differing = int(np.count_nonzero(x != y))
    if differing == 0:
        return Wilcoxon(statistic=0.0, p=1.0, pairs=x.size, differing=0)
    from scipy import stats as scipy_stats  # 0.6 s to import: only to test

    result = scipy_stats.wilcoxon(
        x, y, zero_method="wilcox", correction=False, alternative="two-sided", method="auto"
    )
    return Wilcoxon(float(result.statistic), float(result.pvalue), x.size, differing)


def signed_rank_sums(a: Sequence[float], b: Sequence[float]) -> tuple[float, float]:
    """W+ and W−: the rank sums of the positive and of the negative differences a[i] − b[i]
    (zero differences dropped, ties at their mean rank), the signed-rank test's two sides:
    the larger says which way a significant test points.

    >>> signed_rank_sums([5.0, 1.0, 2.0], [1.0, 2.0, 2.0])  # differences 4, −1, 0
    (2.0, 1.0)
    """
    x, y = _pairs("signed_rank_sums", a, b, least=1)
    d = (x - y)[x != y]
    from scipy import stats as scipy_stats  # 0.6 s to import: only to test

    ranks = scipy_stats.rankdata(np.abs(d))
    return float(ranks[d > 0].sum()), float(ranks[d < 0].sum())


def paired_a12(a: Sequence[float], b: Sequence[float]) -> float:
    """A12 on the pairs: the share of pairs with a[i] > b[i], ties counting half.

    The paired counterpart of :func:`gp.experiments.effects.a12` (the same direction, so
    its magnitudes read alike): 0.5 is no effect, 1 (or 0) every pair's a above (below)
    its b. For fitness, lower is better: below 0.5, a wins most trials.
    """
    x, y = _pairs("paired_a12", a, b, least=1)
    return float((np.count_nonzero(x > y) + 0.5 * np.count_nonzero(x == y)) / x.size)


def _pairs(
    name: str, a: Sequence[float], b: Sequence[float], least: int
) -> tuple[np.ndarray, np.ndarray]:
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.size != y.size or x.size < least:
        raise ValueError(
            f"{name}: expected paired samples of one length, {least} pairs or more, got "
            f"{x.size} and {y.size} values"
        )
    return x, y


def sign_test_p(k: int, n: int) -> float:
    """The two-sided exact sign test's p of k of n pairs favouring one arm (no ties):
    2 · P(X ≥ max(k, n − k)) for X ~ Binomial(n, 1/2), capped at 1 (exact integers)."""
    if not 0 <= k <= n or n < 1:
        raise ValueError(f"sign_test_p: expected 0 ≤ k ≤ n and n ≥ 1, got k = {k}, n = {n}")
    tail = sum(math.comb(n, i) for i in range(max(k, n - k), n + 1))
    return min(1.0, 2 * tail / 2**n)


def detectable_pairs(n: int, comparisons: int = 1, alpha: float = ALPHA) -> int | None:
    """The fewest of n pairs that must favour one arm (none tied) for the two-sided exact
    sign test to be significant after Holm's correction over ``comparisons`` tests,
    whatever their p-values: the smallest k with ``sign_test_p(k, n)`` < alpha / m (Holm's
    first, strictest step; when other tests are significant too, later steps allow more).
    None when even k = n is not enough: 2 / 2ⁿ ≥ alpha / m, too few pairs.

    k / n is then the smallest :func:`paired_a12` (or 1 − it) the design can detect. With
    every pair on one side the sign test's p equals the exact Wilcoxon test's (every rank
    on one side, 2 / 2ⁿ), so both need the same n before anything can be detected; the
    Wilcoxon test may need fewer than k pairs when the larger differences favour the arm.
    """
    if n < 1 or comparisons < 1 or not 0 < alpha < 1:
        raise ValueError(
            f"detectable_pairs: expected n ≥ 1 pairs, m ≥ 1 comparisons and 0 < alpha < 1, "
            f"got n = {n}, m = {comparisons}, alpha = {alpha}"
        )
    threshold, tail, found = alpha / comparisons, 0, None
    for k in range(n, -1, -1):  # p grows as k falls: stop at the first k that fails
        tail += math.comb(n, k)
        if min(1.0, 2 * tail / 2**n) >= threshold:
            break
        found = k
    return found


def normalised_fitness(
    mean: float, vehicles: int, path_length: float, targets: int
) -> float | None:
    """docs/model.md §7: (20 / n) · (115.58 / L) · (4 / |G|) · mean fitness; None for a map
    without targets (recon: the normalisation counts targets)."""
    if targets == 0:
        return None
    scale = (BASELINE_VEHICLES / vehicles) * (BASELINE_PATH_LENGTH / path_length)
    return scale * (BASELINE_TARGETS / targets) * mean


def target_share(mean_reached: float, vehicles: int, targets: int) -> float | None:
    """Mean targets reached as a share of the n · |G| (vehicle, target) pairs available
    (None without targets)."""
    if targets == 0:
        return None
    return mean_reached / (vehicles * targets)


# The tables of a comparison: rows of plain values, as the CSV files and the report hold them.

DESCRIPTION_FIELDS = (
    "configuration", "controller", "measure", "n", "mean", "median", "min", "max", "variance",
    "std", "normalised_mean", "share_of_available",
)  # fmt: skip
TTEST_FIELDS = (
    "configuration", "measure", "controller_a", "controller_b", "mean_a", "mean_b", "t", "df", "p",
    "significant", "verdict", "p_holm", "mw_u", "mw_p", "mw_p_holm", "a12", "a12_magnitude",
    "wx_p", "wx_p_holm", "paired_a12", "paired_verdict",
)  # fmt: skip


def samples(trials: Iterable[Trial]) -> dict[tuple[str, str], dict[str, list[float]]]:
    """Each (controller, configuration) cell's values of every measure its configuration's
    trials all report, in trial order."""
    cells: dict[tuple[str, str], dict[str, list[float]]] = {}
    trials = sorted(trials, key=lambda t: (t.controller, t.configuration, t.trial))
    by_configuration: dict[str, list[Trial]] = {}
    for trial in trials:
        by_configuration.setdefault(trial.configuration, []).append(trial)
    measured = {name: measures_of(group) for name, group in by_configuration.items()}
    for trial in trials:
        measures = measured[trial.configuration]
        cell = cells.setdefault((trial.controller, trial.configuration), {m: [] for m in measures})
        for measure in measures:
            cell[measure].append(float(getattr(trial, measure)))
    return cells


def description_rows(comparison: Comparison, trials: Iterable[Trial]) -> list[dict[str, object]]:
    """The descriptive table: one row per configuration × controller × measure."""
    cells = samples(trials)
    return [
        _summary_row(cfg, ctl.label, measure, describe(cells[ctl.label, cfg.name][measure]))
        for cfg in comparison.configurations
        for ctl in comparison.controllers
        for measure in cells[ctl.label, cfg.name]
    ]


def _summary_row(cfg: Configuration, label: str, measure: str, d: Description) -> dict:
    row = {"configuration": cfg.name, "controller": label, "measure": measure, **vars(d)}
    row["normalised_mean"] = (
        normalised_fitness(d.mean, cfg.vehicles, cfg.path_length, cfg.targets)
        if measure == "fitness"
        else None
    )
    row["share_of_available"] = (
        target_share(d.mean, cfg.vehicles, cfg.targets) if measure == "targets_reached" else None
    )
    return row


def ttest_rows(comparison: Comparison, trials: Iterable[Trial]) -> list[dict[str, object]]:
    """Every pair of controllers, for every configuration and measure: the Welch test, the
    Mann–Whitney U test and A12 (the thesis's, unpaired), and, since every controller flies
    the same trials (trial k from the same seed), the Wilcoxon signed-rank test by trial
    and the paired A12 with its verdict; each p-value also Holm-corrected across the pairs
    of the configuration and measure (:mod:`gp.experiments.effects`)."""
    cells = samples(trials)
    rows = []
    labels = [c.label for c in comparison.controllers]
    for cfg in comparison.configurations:
        for measure in cells[labels[0], cfg.name] if labels else ():
            family: list[dict[str, Any]] = []
            for a, b in combinations([c.label for c in comparison.controllers], 2):
                x, y = cells[a, cfg.name][measure], cells[b, cfg.name][measure]
                family.append(
                    _ttest_row(cfg.name, measure, a, b, x, y) | _effects(x, y) | _paired(x, y)
                )
            for key in ("p", "mw_p", "wx_p"):
                for row, adjusted in zip(family, holm([r[key] for r in family]), strict=True):
                    row[f"{key}_holm"] = adjusted
            for row in family:
                row["paired_verdict"] = _paired_verdict(row, measure)
            rows += family
    return rows


def _paired(x: list, y: list) -> dict[str, object]:
    """The Wilcoxon signed-rank test of trial-by-trial differences, and the paired A12."""
    plus, minus = signed_rank_sums(x, y)
    return {"wx_p": wilcoxon_signed_rank(x, y).p, "paired_a12": paired_a12(x, y),
            "_a_higher": plus > minus}  # fmt: skip


def _paired_verdict(row: dict, measure: str) -> str:
    """Which controller the paired test (Holm) favours, by the side of its larger rank sum,
    or "not significant" (the row's working key ``_a_higher`` is removed)."""
    a_higher = row.pop("_a_higher")
    if not row["wx_p_holm"] < ALPHA:
        return "not significant"
    if measure in NEITHER_BETTER:
        return f"{row['controller_a'] if a_higher else row['controller_b']} higher"
    a_better = a_higher if measure in HIGHER_IS_BETTER else not a_higher
    return f"{row['controller_a'] if a_better else row['controller_b']} better"


def _effects(x: list, y: list) -> dict[str, object]:
    test, effect = mann_whitney(x, y), a12(x, y)
    return {"mw_u": test.u, "mw_p": test.p, "a12": effect, "a12_magnitude": magnitude(effect)}


def _ttest_row(config: str, measure: str, a: str, b: str, x: list, y: list) -> dict:
    test = welch(x, y)
    mean_a, mean_b = float(np.mean(x)), float(np.mean(y))
    a_better = (mean_a > mean_b) if measure in HIGHER_IS_BETTER else (mean_a < mean_b)
    verdict = f"{a if a_better else b} better" if test.significant else "not significant"
    if measure in NEITHER_BETTER and test.significant:
        verdict = f"{a if mean_a > mean_b else b} higher"
    return {
        "configuration": config,
        "measure": measure,
        "controller_a": a,
        "controller_b": b,
        "mean_a": mean_a,
        "mean_b": mean_b,
        "t": test.t,
        "df": test.df,
        "p": test.p,
        "significant": test.significant,
        "verdict": verdict,
    }
