"""One colour rule for every picture: the PNG's, the GIF's and the live window's vehicles."""

import numpy as np
import pytest

from simulator.colours import ROLE_FLYING, ROLE_TRAILS, rgba, role_colour, vehicle_colours


@pytest.mark.parametrize(
    ("roles", "vehicles", "colours"),
    [
        (None, 3, [ROLE_FLYING[0]] * 3),  # one program: role 0's
        (np.array([0, 0, 1]), 0, [ROLE_FLYING[0], ROLE_FLYING[0], ROLE_FLYING[1]]),
        (np.array([1, 0]), 0, [ROLE_FLYING[1], ROLE_FLYING[0]]),  # by role, not by place
        (np.array([6, 7]), 0, [ROLE_FLYING[0], ROLE_FLYING[1]]),  # past the sixth: again
    ],
)
def test_each_vehicle_takes_its_role_s_colour(roles, vehicles, colours):
    assert vehicle_colours(roles, vehicles) == colours


def test_the_two_teams_differ_and_their_trails_differ_from_their_markers():
    assert role_colour(ROLE_FLYING, 0) != role_colour(ROLE_FLYING, 1)
    assert not set(ROLE_TRAILS) & set(ROLE_FLYING)


@pytest.mark.parametrize(
    ("colour", "alpha", "expected"),
    [
        ("#000080", 1.0, (0.0, 0.0, 128 / 255, 1.0)),
        ("#006400", 0.5, (0.0, 100 / 255, 0.0, 0.5)),
        ("#ffffff", 1.0, (1.0, 1.0, 1.0, 1.0)),
    ],
)
def test_a_colour_in_pybullet_s_form(colour, alpha, expected):
    assert rgba(colour, alpha) == expected


@pytest.mark.parametrize("colour", ["navy", "#00008", "#0000800"])
def test_a_colour_not_in_hex_is_refused(colour):
    with pytest.raises(ValueError, match="expected a colour #rrggbb"):
        rgba(colour)
