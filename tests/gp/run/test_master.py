"""The master tournament's reading: each side's champion and the CIAO curves."""

import math

import numpy as np
import pytest

from gp.run.master import Tournament, ciao, ciao_table

NAN = math.nan


@pytest.mark.parametrize(
    ("raiders", "guards", "raider_curve", "guard_curve"),
    [
        # raiders' generation g against guards' 0..g (rows: raider generation)
        ([[1, 9, 9], [2, 3, 9], [4, 5, 6]], [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
         [1, 2.5, 5], [0, 0, 0]),
        # guards' generation g against raiders' 0..g (columns: guard generation)
        ([[0, 0], [0, 0]], [[1, 4], [9, 2]], [0, 0], [1, 3]),
        # more raider generations than guard ones: all the guards' are ancestors
        ([[1, 2], [3, 4], [5, 6]], [[0, 0], [0, 0], [0, 0]], [1, 3.5, 5.5], [0, 0]),
        # a failed pair is left out of its mean, a generation of failures is missing
        ([[NAN, 1], [2, NAN]], [[NAN, 1], [1, NAN]], [NAN, 2], [NAN, 1]),
    ],
)  # fmt: skip
def test_each_champion_is_judged_against_its_ancestors(raiders, guards, raider_curve,
                                                       guard_curve):  # fmt: skip
    tournament = Tournament((np.array(raiders, float), np.array(guards, float)), [])
    got = ciao(tournament)
    np.testing.assert_array_equal(got[0], raider_curve)
    np.testing.assert_array_equal(got[1], guard_curve)


def test_ciao_csv_has_a_row_a_generation_and_blanks_for_what_is_missing():
    text = ciao_table((np.array([1.5, NAN]), np.array([2.0])))
    assert text.splitlines() == ["generation,raiders,guards", "0,1.5,2.0", "1,,"]
