"""Mann–Whitney U, Vargha–Delaney A12 and Holm's correction, against their definitions."""

import itertools

import numpy as np
import pytest
from scipy import stats as scipy_stats

from gp.experiments.compare import Comparison, Configuration, Contender, Trial
from gp.experiments.effects import a12, holm, magnitude, mann_whitney
from gp.experiments.stats import TTEST_FIELDS, ttest_rows


def a12_by_counting(a, b):
    """P(A > B) + P(A = B) / 2 over every pair: the definition."""
    pairs = list(itertools.product(a, b))
    return sum((x > y) + 0.5 * (x == y) for x, y in pairs) / len(pairs)


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ([1, 2, 3], [1, 2, 3]),
        ([4, 5], [1, 2]),
        ([1, 1, 2, 9], [1, 3]),
        ([0, 0, 0], [0, 1]),
        (list(np.random.default_rng(3).normal(size=40)), list(np.random.default_rng(4).normal(
            size=25))),
    ],
)  # fmt: skip
def test_a12_is_the_probability_of_a_larger_value_ties_half(a, b):
    assert a12(a, b) == pytest.approx(a12_by_counting(a, b), abs=1e-12)
    assert a12(a, b) + a12(b, a) == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("effect", "name"),
    [(0.5, "negligible"), (0.55, "negligible"), (0.4, "small"), (0.7, "medium"), (0.05, "large")],
)
def test_a12_magnitudes_are_vargha_and_delaneys(effect, name):
    assert magnitude(effect) == name


def test_mann_whitney_is_scipys_two_sided_test():
    rng = np.random.default_rng(7)
    x, y = rng.normal(0, 1, 30), rng.normal(0.8, 1, 30)
    test = mann_whitney(x, y)
    expected = scipy_stats.mannwhitneyu(x, y, alternative="two-sided")
    assert (test.u, test.p) == (expected.statistic, expected.pvalue)
    assert test.u / (30 * 30) == pytest.approx(a12(x, y))  # U / (m n) is A12


def test_two_identical_constant_samples_differ_in_nothing():
    assert mann_whitney([2, 2, 2], [2, 2]).p == 1.0


@pytest.mark.parametrize(
    ("p", "adjusted"),
    [
        ([0.01, 0.04, 0.03], [0.03, 0.06, 0.06]),
        ([0.5], [0.5]),
        ([0.2, 0.6, 0.9], [0.6, 1.0, 1.0]),  # capped at 1
        ([0.001, 0.001], [0.002, 0.002]),
        ([], []),
    ],
)
def test_holm_step_down(p, adjusted):
    assert holm(p) == pytest.approx(adjusted)


def test_holm_is_applied_within_each_configuration_and_measure():
    labels = ("a", "b", "c")
    controllers = tuple(Contender(x, x, x) for x in labels)
    configurations = (Configuration("one", "baseline", 20, 10.0, 4, 115.58),)
    rng = np.random.default_rng(1)
    trials = [
        Trial(
            x,
            "one",
            k,
            k,
            float(rng.normal(i)),
            int(rng.integers(5)),
            0,
            1.0,
            2.0,
            0.0,
            0,
            0,
            0,
            None,
        )  # fmt: skip
        for i, x in enumerate(labels)
        for k in range(14)  # above 13 tied trials scipy's Wilcoxon is asymptotic, not 2^n
    ]
    rows = ttest_rows(Comparison(controllers, configurations, 14, 0), trials)
    assert set(TTEST_FIELDS) == set(rows[0])
    fitness = [r for r in rows if r["measure"] == "fitness"]
    assert len(fitness) == 3  # the three pairs form one family
    assert [r["p_holm"] for r in fitness] == pytest.approx(holm([r["p"] for r in fitness]))
    assert [r["mw_p_holm"] for r in fitness] == pytest.approx(holm([r["mw_p"] for r in fitness]))
    assert [r["wx_p_holm"] for r in fitness] == pytest.approx(holm([r["wx_p"] for r in fitness]))


def _trials(fitness: dict[str, list[float]]) -> list[Trial]:
    return [
        Trial(label, "one", k, k, f, 0, 0, 1.0, 2.0, 0.0, 0, 0, 0, None)
        for label, values in fitness.items()
        for k, f in enumerate(values)
    ]


@pytest.mark.parametrize(
    ("a", "b", "verdict", "paired"),
    [
        # trial k shares its start, so a large noise common to both: a is lower by 1 in
        # every trial; unpaired tests see the noise, the paired one sees the difference
        ([100.0 * k - 1 for k in range(12)], [100.0 * k for k in range(12)],
         "not significant", "a better"),
        ([100.0 * k + 1 for k in range(12)], [100.0 * k for k in range(12)],
         "not significant", "b better"),
        ([float(k) for k in range(12)], [float(k) for k in range(12)],
         "not significant", "not significant"),
        # the larger differences decide the side, not the count of trials: a is higher in
        # 21 of 40 trials, by 1 to 21, and lower in 19, by 22 to 40 (W+ 231, W− 589)
        ([1000.0 * k + (k + 1 if k < 21 else -(k + 1)) for k in range(40)],
         [1000.0 * k for k in range(40)], "not significant", "a better"),
    ],
)  # fmt: skip
def test_the_paired_verdict_reads_the_trials_as_pairs(a, b, verdict, paired):
    controllers = (Contender("a", "a", "a"), Contender("b", "b", "b"))
    configurations = (Configuration("one", "baseline", 20, 10.0, 4, 115.58),)
    trials = _trials({"a": a, "b": b})
    rows = ttest_rows(Comparison(controllers, configurations, len(a), 0), trials)
    (row,) = [r for r in rows if r["measure"] == "fitness"]
    assert (row["verdict"], row["paired_verdict"]) == (verdict, paired)
    if paired == "a better" and len(a) == 40:
        assert row["paired_a12"] > 0.5  # most trials favour b: the rank sums decide
    assert "_a_higher" not in row  # the working key is not written out
