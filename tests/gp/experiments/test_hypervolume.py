import pytest

from gp.experiments.hypervolume import hypervolume

MIN2 = ((-1.0, -1.0), (1.0, 1.0), (0.0, 0.0))  # weights, reference, ideal: the unit square


@pytest.mark.parametrize(
    ("points", "corners", "expected"),
    [
        ([], MIN2, 0.0),
        ([(0.0, 0.0)], MIN2, 1.0),  # at the ideal: the whole box
        ([(0.5, 0.5)], MIN2, 0.25),
        ([(0.25, 0.5), (0.5, 0.25)], MIN2, 0.5),  # the union, their overlap once
        ([(0.25, 0.5), (0.5, 0.25), (0.5, 0.5)], MIN2, 0.5),  # a dominated point adds nothing
        ([(1.0, 0.0)], MIN2, 0.0),  # on the reference in one objective: nothing
        ([(2.0, 0.0)], MIN2, 0.0),  # beyond it
        # a maximised objective (targets) beside a minimised one (crashes), unscaled units:
        # crashes 5 of 20, targets 60 of 80 -> (1 - 0.25) * 0.75
        ([(5.0, 60.0)], ((-1.0, 1.0), (20.0, 0.0), (0.0, 80.0)), 0.5625),
        ([(5.0, 60.0)], ((-1.0, 1.0), (40.0, 0.0), (0.0, 80.0)), 0.65625),  # a farther reference
    ],
)
def test_the_share_of_the_box_the_points_dominate(points, corners, expected):
    weights, reference, ideal = corners
    assert hypervolume(points, weights, reference, ideal) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("points", "weights", "reference", "ideal", "message"),
    [
        ([(1.0,)], (-1.0, -1.0), (1.0, 1.0), (0.0, 0.0), r"expected 2 objectives .* got \[1\]"),
        ([], (-1.0, -1.0), (1.0,), (0.0, 0.0), "got .*, 1 and 2"),
        ([], (-1.0, 0.5), (1.0, 1.0), (0.0, 0.0), r"expected -1 \(minimised\) or \+1"),
        ([], (-1.0, 1.0), (1.0, 1.0), (0.0, 0.0), "an ideal .* better than the reference"),
        ([], (-1.0, -1.0), (0.0, 1.0), (0.0, 0.0), "an ideal .* better than the reference"),
        ([(float("nan"), 0.5)], *MIN2, "expected finite objectives"),  # moocore would hang
        ([(0.5, float("inf"))], *MIN2, "expected finite objectives"),
        ([(-0.5, 0.5)], *MIN2, r"no better than the ideal \(0.0, 0.0\), got \(-0.5, 0.5\)"),
        ([(5.0, 90.0)], (-1.0, 1.0), (20.0, 0.0), (0.0, 80.0), "no better than the ideal"),
    ],
)
def test_what_cannot_be_measured_is_refused(points, weights, reference, ideal, message):
    with pytest.raises(ValueError, match=message):
        hypervolume(points, weights, reference, ideal)
