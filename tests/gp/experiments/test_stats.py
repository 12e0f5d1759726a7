"""The comparison statistics against values computed independently, from the formulas."""

import math

import pytest

from gp.experiments.stats import describe, normalised_fitness, target_share, welch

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
