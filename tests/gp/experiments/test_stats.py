"""The comparison statistics against values computed independently, from the formulas."""

import itertools
import math

import numpy as np
import pytest
from scipy import stats as scipy_stats

from gp.experiments.effects import holm
from gp.experiments.stats import (
    beats,
    describe,
    detectable_pairs,
    normalised_fitness,
    paired_a12,
    sign_test_p,
    target_share,
    welch,
    wilcoxon_signed_rank,
)

# Wikipedia's "Welch's t-test", example 1: published t = -2.46, df = 24.99, p = 0.021.
A1 = [27.5, 21.0, 19.0, 23.6, 17.0, 17.9, 16.9, 20.1, 21.9, 22.6, 23.1, 19.6, 19.0, 21.7, 21.4]
A2 = [27.1, 22.0, 20.8, 23.4, 23.4, 23.5, 25.8, 22.0, 24.8, 20.2, 21.9, 22.1, 22.9, 20.5, 24.4]


def _mean(xs):
    return sum(xs) / len(xs)


def _sample_variance(xs):
    m = _mean(xs)
    return sum((x - m) ** 2 for x in xs) / (len(xs) - 1)


def _welch_by_hand(a, b):
    """t and the Welch–Satterthwaite degrees of freedom, straight from the formulas."""
    va, vb = _sample_variance(a) / len(a), _sample_variance(b) / len(b)
    t = (_mean(a) - _mean(b)) / math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    return t, df


def _two_sided_p(t, df, steps=20000):
    """2 · P(T > |t|) by Simpson's rule over the Student t density (no scipy)."""
    log_c = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)

    def density(x):
        return math.exp(log_c - (df + 1) / 2 * math.log1p(x * x / df))

    # P(T > |t|) = 1/2 - integral of the density from 0 to |t|.
    h = abs(t) / steps
    inner = sum((4 if i % 2 else 2) * density(i * h) for i in range(1, steps))
    integral = h / 3 * (density(0.0) + inner + density(abs(t)))
    return 2 * (0.5 - integral)


def test_welch_matches_the_hand_computed_formulas():
    t, df = _welch_by_hand(A1, A2)
    result = welch(A1, A2)
    assert result.t == pytest.approx(t, rel=1e-12)
    assert result.df == pytest.approx(df, rel=1e-12)
    assert result.p == pytest.approx(_two_sided_p(t, df), abs=1e-9)
    assert result.significant


def test_welch_matches_the_published_example():
    result = welch(A1, A2)
    assert (round(result.t, 2), round(result.df, 2), round(result.p, 3)) == (-2.46, 24.99, 0.021)


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ([1.0, 2.0, 3.0, 4.0], [2.0, 4.0, 5.0, 9.0]),  # unequal variances, not significant
        ([0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 1.0, 2.0]),  # one sample constant
        ([10.0, 11.0, 12.5, 9.5, 10.2, 11.1], [1.0, 0.5, 2.0, 1.5]),  # clearly different
    ],
)
def test_welch_table_against_the_formulas(a, b):
    t, df = _welch_by_hand(a, b)
    result = welch(a, b)
    assert (result.t, result.df) == pytest.approx((t, df), rel=1e-12)
    assert result.p == pytest.approx(_two_sided_p(t, df), abs=1e-8)
    assert result.significant == (_two_sided_p(t, df) < 0.05)


@pytest.mark.parametrize(
    ("a", "b", "t", "p", "significant"),
    [
        ([0.0] * 5, [0.0] * 5, 0.0, 1.0, False),  # no crashes for either: no difference
        ([1.0] * 5, [3.0] * 4, -math.inf, 0.0, True),  # constant but different
        ([3.0] * 4, [1.0] * 5, math.inf, 0.0, True),
    ],
)
def test_welch_of_two_constant_samples_is_defined_without_warnings(a, b, t, p, significant):
    result = welch(a, b)  # filterwarnings=error: a warning here fails the test
    assert (result.t, result.p, result.significant) == (t, p, significant)
    assert math.isnan(result.df)


def test_welch_of_nearly_constant_samples_raises_no_warning():
    result = welch([1.0] * 9 + [1.0 + 1e-15], [1.0] * 10)
    assert not result.significant


@pytest.mark.parametrize(("a", "b"), [([1.0], [1.0, 2.0]), ([], [1.0, 2.0])])
def test_welch_refuses_samples_too_small(a, b):
    with pytest.raises(ValueError, match="2 or more"):
        welch(a, b)


def test_describe_uses_the_sample_variance():
    values = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]  # mean 5, squares sum to 32
    d = describe(values)
    assert (d.n, d.mean, d.median, d.min, d.max) == (8, 5.0, 4.5, 2.0, 9.0)
    assert d.variance == pytest.approx(32 / 7)
    assert d.std == pytest.approx(math.sqrt(32 / 7))


def test_describe_of_one_value_has_no_spread_and_of_none_is_refused():
    d = describe([3.0])
    assert (d.mean, d.median) == (3.0, 3.0)
    assert math.isnan(d.variance) and math.isnan(d.std)
    with pytest.raises(ValueError, match="empty"):
        describe([])


@pytest.mark.parametrize(
    ("mean", "vehicles", "path_length", "targets", "expected"),
    [
        (100.0, 20, 115.58, 4, 100.0),  # the baseline is its own reference
        (100.0, 40, 115.58, 4, 50.0),  # twice the swarm: half
        (100.0, 20, 167.18, 6, 100.0 * 115.58 / 167.18 * 4 / 6),  # map3
    ],
)
def test_normalised_fitness(mean, vehicles, path_length, targets, expected):
    assert normalised_fitness(mean, vehicles, path_length, targets) == pytest.approx(expected)


def test_target_share_counts_vehicle_target_pairs():
    assert target_share(40.0, 20, 4) == pytest.approx(0.5)


# --- paired samples: the Wilcoxon signed-rank test, A12 on the pairs, the detectable effect

# Wikipedia's "Wilcoxon signed-rank test" example: one pair tied, two |differences| tied;
# W+ = 27 and W− = 18 over the 9 differing pairs.
W1 = [125, 115, 130, 140, 140, 115, 140, 125, 140, 135]
W2 = [110, 122, 125, 120, 140, 124, 123, 137, 135, 145]


def _ranks(values):
    """1-based ranks, ties sharing their mean rank."""
    order = sorted(values)
    return [order.index(v) + 1 + (order.count(v) - 1) / 2 for v in values]


def _signed_rank_by_hand(a, b):
    """min(W+, W−) and the two-sided p of W+ under every sign of the ranks (the exact null
    when there are no ties; the exact permutation distribution when there are)."""
    d = [x - y for x, y in zip(a, b, strict=True) if x != y]
    ranks = _ranks([abs(x) for x in d])
    w_plus = sum(r for r, x in zip(ranks, d, strict=True) if x > 0)
    sums = [sum(r for r, s in zip(ranks, signs, strict=True) if s) for signs in
            itertools.product((False, True), repeat=len(d))]  # fmt: skip
    below = sum(w <= w_plus + 1e-9 for w in sums) / len(sums)
    above = sum(w >= w_plus - 1e-9 for w in sums) / len(sums)
    return min(w_plus, sum(ranks) - w_plus), min(1.0, 2 * min(below, above))


@pytest.mark.parametrize(
    ("a", "b", "differing"),
    [
        (W1, W2, 9),  # a zero and tied ranks: the exact permutation distribution
        (W2, W1, 9),  # the same test, the other way round
        ([1.0, 2.0, 3.0, 4.0, 5.0, 6.0], [1.5, 4.0, 2.0, 8.0, 9.5, 12.5], 6),  # no ties: exact
        ([1, 2, 3, 4, 5, 6], [2, 3, 4, 5, 6, 8], 6),  # every pair one way: p = 2 / 2^6
        ([3.0, 1.0, 4.0, 1.0, 5.0], [3.0, 2.0, 4.0, 0.5, 5.0], 2),  # mostly tied pairs
        ([5.0, 1.0], [1.0, 2.0], 2),
    ],
)
def test_wilcoxon_signed_rank_matches_the_count_over_every_sign(a, b, differing):
    statistic, p = _signed_rank_by_hand(a, b)
    test = wilcoxon_signed_rank(a, b)
    assert (test.statistic, test.pairs, test.differing) == (statistic, len(a), differing)
    assert test.p == pytest.approx(p, rel=1e-12)


def test_wilcoxon_signed_rank_of_the_published_example():
    test = wilcoxon_signed_rank(W2, W1)
    assert (test.statistic, test.differing) == (18.0, 9)
    assert test.p == pytest.approx(324 / 512, rel=1e-12)  # 2 · P(W+ ≤ 18) over 2^9 signs
    assert test.p > 0.05  # the example's conclusion: no significant difference


def test_wilcoxon_signed_rank_of_many_pairs_is_the_normal_approximation():
    rng = np.random.default_rng(5)
    a = rng.normal(0.0, 1.0, 60)
    b = a + rng.normal(0.3, 1.0, 60)  # 60 > 50 pairs, no ties: the normal approximation
    d = a - b
    n, ranks = d.size, scipy_stats.rankdata(np.abs(d))
    w_plus = float(ranks[d > 0].sum())
    z = (w_plus - n * (n + 1) / 4) / math.sqrt(n * (n + 1) * (2 * n + 1) / 24)
    test = wilcoxon_signed_rank(a, b)
    assert test.statistic == min(w_plus, n * (n + 1) / 2 - w_plus)
    assert test.p == pytest.approx(math.erfc(abs(z) / math.sqrt(2)), rel=1e-9)


@pytest.mark.parametrize("pairs", [2, 5, 80])
def test_wilcoxon_signed_rank_of_no_difference_at_all_is_p_1_without_a_warning(pairs):
    test = wilcoxon_signed_rank([0.0] * pairs, [0.0] * pairs)  # filterwarnings = error
    assert (test.statistic, test.p, test.pairs, test.differing) == (0.0, 1.0, pairs, 0)


@pytest.mark.parametrize(
    ("a", "b", "got"),
    [([1.0], [2.0], "1 and 1"), ([], [], "0 and 0"), ([1.0, 2.0], [1.0, 2.0, 3.0], "2 and 3")],
)
def test_wilcoxon_signed_rank_refuses_fewer_than_2_pairs_or_unpaired_samples(a, b, got):
    with pytest.raises(ValueError, match=f"2 pairs or more, got {got} values"):
        wilcoxon_signed_rank(a, b)


@pytest.mark.parametrize(
    ("a", "b", "effect"),
    [
        ([5.0, 6.0], [1.0, 2.0], 1.0),  # every a above its b
        ([1.0, 2.0], [5.0, 0.0], 0.5),  # one each way
        ([1.0, 2.0, 3.0], [0.0, 2.0, 4.0], 0.5),  # one above, one tied, one below
        ([1.0, 1.0, 1.0, 1.0], [2.0, 2.0, 0.0, 1.0], 0.375),  # (1 + 1/2) / 4
        ([0.0] * 3, [0.0] * 3, 0.5),
        ([7.0], [9.0], 0.0),
    ],
)
def test_paired_a12_is_the_share_of_pairs_a_above_b_ties_half(a, b, effect):
    assert paired_a12(a, b) == effect
    assert paired_a12(b, a) == 1.0 - effect


def test_paired_a12_pairs_each_value_with_its_own_not_with_all():
    a, b = [1.0, 2.0, 3.0], [0.5, 1.5, 2.5]  # each a above its b, not above every b
    assert paired_a12(a, b) == 1.0


@pytest.mark.parametrize(("a", "b"), [([], []), ([1.0], [1.0, 2.0])])
def test_paired_a12_refuses_unpaired_or_empty_samples(a, b):
    with pytest.raises(ValueError, match="paired_a12: expected paired samples of one length"):
        paired_a12(a, b)


@pytest.mark.parametrize(
    ("k", "n", "p"),
    [
        (6, 6, 2 / 64),
        (0, 6, 2 / 64),  # one arm favoured by none: the other by all
        (5, 6, 2 * 7 / 64),
        (3, 6, 1.0),
        (9, 10, 2 * 11 / 1024),
        (1, 1, 1.0),
        (61, 100, 2 * sum(math.comb(100, i) for i in range(61, 101)) / 2**100),
    ],
)
def test_sign_test_p_is_twice_the_binomial_tail(k, n, p):
    assert sign_test_p(k, n) == pytest.approx(p, rel=1e-12)


def test_sign_test_p_is_scipys_two_sided_binomial_test():
    for n in range(1, 31):
        for k in range(n + 1):
            expected = scipy_stats.binomtest(k, n, 0.5).pvalue
            assert sign_test_p(k, n) == pytest.approx(expected, rel=1e-9), (k, n)


@pytest.mark.parametrize(
    ("n", "m", "alpha", "k"),
    [
        (5, 1, 0.05, None),  # 2 / 2^5 = 0.0625: five pairs can never be significant
        (6, 1, 0.05, 6),  # 2 / 2^6 = 0.031: only all six on one side
        (10, 1, 0.05, 9),  # 9 of 10: p = 0.021; 8 of 10: p = 0.109
        (20, 1, 0.05, 15),
        (100, 1, 0.05, 61),  # p(61) = 0.035, p(60) = 0.057
        (6, 2, 0.05, None),  # Holm over two: 0.031 ≥ 0.025
        (8, 6, 0.05, 8),  # 2 / 256 = 0.0078 < 0.05 / 6; 7 of 8: 0.070
        (100, 6, 0.05, 64),
        (10, 1, 0.01, 10),
    ],
)
def test_detectable_pairs_is_the_fewest_that_holm_lets_through(n, m, alpha, k):
    assert detectable_pairs(n, m, alpha) == k
    others = [1.0] * (m - 1)  # the worst case: no other test significant
    if k is not None:  # significant after Holm, whatever the other m − 1 tests gave
        assert holm([sign_test_p(k, n), *others])[0] < alpha
    fewer = n if k is None else k - 1  # one pair fewer (or all n, when none is enough)
    assert holm([sign_test_p(fewer, n), *others])[0] >= alpha


@pytest.mark.parametrize("n", [6, 7, 8, 10])
def test_every_pair_on_one_side_gives_the_exact_wilcoxon_test_the_sign_test_s_p(n):
    a = [float(i) for i in range(1, n + 1)]  # differences 1 .. n, all positive, no ties
    assert wilcoxon_signed_rank(a, [0.0] * n).p == pytest.approx(sign_test_p(n, n), rel=1e-12)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0,), "n ≥ 1 pairs, m ≥ 1 comparisons and 0 < alpha < 1, got n = 0, m = 1"),
        ((10, 0), "got n = 10, m = 0, alpha = 0.05"),
        ((10, 1, 1.0), "got n = 10, m = 1, alpha = 1.0"),
    ],
)
def test_detectable_pairs_refuses_an_impossible_design(args, message):
    with pytest.raises(ValueError, match=message):
        detectable_pairs(*args)


@pytest.mark.parametrize(("k", "n"), [(7, 6), (-1, 6), (0, 0)])
def test_sign_test_p_refuses_counts_out_of_range(k, n):
    with pytest.raises(ValueError, match=f"0 ≤ k ≤ n and n ≥ 1, got k = {k}, n = {n}"):
        sign_test_p(k, n)


@pytest.mark.parametrize(
    ("a", "b", "beaten"),
    [
        ([1.0, 2.0, 3.0], [10.0, 11.0, 12.0], True),  # lower and shown
        ([10.0, 11.0, 12.0], [1.0, 2.0, 3.0], False),  # shown, but higher
        ([1.0, 9.0, 2.0], [3.0, 8.0, 4.0], False),  # lower, not shown
        ([5.0, 5.0], [5.0, 5.0], False),  # the same
        ([4.0, 4.0], [5.0, 5.0], True),  # constant samples apart: p = 0
    ],
)
def test_a_fitness_beats_another_when_lower_and_shown_by_welch(a, b, beaten):
    assert beats(a, b) is beaten
