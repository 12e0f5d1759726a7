"""Diversity from evolution.csv: the share of novel children and where a run converged."""

import pytest

from gp.plots.diversity import Convergence, converged_at, read, trailing_mean
from tests.gp.plots.handmade import rows

P = 4  # the population (every island's members): the first 4 rows, and the window


@pytest.mark.parametrize(
    ("novel", "population", "expected"),
    [
        # the last novel child is bred child 1: the first window without one ends at row 9
        ("1111 1100 0000 00", P, Convergence(9, 109)),
        ("1111 0000 0", P, Convergence(7, 107)),  # from the first full window on
        ("1111 0000", P, Convergence(7, 107)),  # one full window is enough
        ("1111 000", P, None),  # not one full window of children yet
        ("1111", P, None),  # the initial population alone
        ("1111 1000 1000 1000", P, None),  # one novel child in every 4 to the end
        ("1111 0000 0000 1000", P, None),  # converged, then a novel child late: not (yet)
        ("1111 0000 1000 0000 0", P, Convergence(12, 112)),  # recovered, converged again
        ("0000 0000", P, Convergence(7, 107)),  # the initial population does not count
        ("1" * 20 + "0" * 19 + "1", 20, None),  # 1 in 20 is 5 %: not below it
        ("1" * 40 + "0" * 39 + "1", 40, Convergence(79, 179)),  # 1 in 40 is 2.5 %
    ],
)
def test_where_a_run_converged(novel, population, expected):
    assert converged_at(rows(novel), population) == expected


def test_a_run_older_than_the_diversity_columns_says_nothing():
    old = rows("1111 0000 0000", diversity=False)
    assert read(old, P) is None and converged_at(old, P) is None
    assert converged_at([], P) is None


def test_the_share_of_novel_children_is_over_bred_children_only():
    seen = read(rows("0000 1100 00"), P)
    assert seen.novel_share().tolist() == [1.0, 1.0, 2 / 3, 2 / 4, 1 / 4, 0.0]
    assert seen.distinct.tolist() == list(range(100, 110))


def test_the_trailing_mean_is_of_the_last_window():
    assert trailing_mean([1.0, 3.0, 5.0, 7.0], 2).tolist() == [1.0, 2.0, 4.0, 6.0]
    assert trailing_mean([], 3).tolist() == []
