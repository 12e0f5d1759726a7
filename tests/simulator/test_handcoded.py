"""The hand-coded controller of docs/model.md §8: its formula, and a real share of the targets."""

from types import SimpleNamespace

import numpy as np
import pytest

from simulator.config import SimConfig
from simulator.loading import load_controller
from simulator.maps import load_map
from simulator.trial import run_trials
from tests.simulator.conftest import controller_path


def test_desired_velocity_is_v0_plus_half_the_commanded_acceleration():
    ctl = load_controller("handcoded")
    s = SimpleNamespace(
        myCurVelocity=np.array([[1.0, 0, 0]]),
        avoidVector=np.array([[0.0, 1, 0]]),
        centerVector=np.array([[0.0, 0, 2]]),
        getTargetPosition=np.array([[4.0, 0, 0]]),
        noise=np.array([[0.5, -0.5, 0]]),
    )
    # a = 5·(0,1,0) + (0,0,2) + 3·(4,0,0) + 2·(0.5,−0.5,0) = (13, 4, 2)
    np.testing.assert_allclose(ctl(s, 1), [[1 + 6.5, 2, 1]])
    assert set(ctl.terminals) == {"myCurVelocity", "avoidVector", "centerVector"} | {
        "getTargetPosition",
        "noise",
    }


@pytest.mark.parametrize("map_name", ["baseline", "map2", "map3"])
def test_reaches_a_real_share_of_the_targets_on_every_map(map_name):
    world = load_map(map_name)

    def share(controller: str) -> float:
        results = run_trials(load_controller(controller), world, SimConfig(), 0, 3)
        return np.mean([r.targets_reached for r in results]) / (20 * len(world.targets))

    handcoded = share("handcoded")
    assert handcoded > 0.2  # the 100-trial figures are in the README, "The simulator"
    # flying straight on from the same starts reaches few: the share is the controller's
    assert handcoded > share(controller_path("keep_velocity")) + 0.1


def test_unit_urges_are_each_scaled_to_length_one_before_weighting():
    ctl = load_controller("handcoded-unit")
    s = SimpleNamespace(
        myCurVelocity=np.array([[1.0, 0, 0], [1.0, 0, 0]]),
        avoidVector=np.array([[0.0, 0.2, 0], [0.0, 0, 0]]),  # a zero urge stays zero
        centerVector=np.array([[0.0, 0, 7], [0.0, 0, 7]]),
        getTargetPosition=np.array([[40.0, 0, 0], [0.0, -3, 0]]),
        noise=np.array([[0.6, -0.8, 0], [0.6, -0.8, 0]]),
    )
    # row 0: a = 5·(0,1,0) + (0,0,1) + 3·(1,0,0) + 2·(0.6,−0.8,0) = (4.2, 3.4, 1)
    # row 1: a = 0 + (0,0,1) + 3·(0,−1,0) + (1.2,−1.6,0) = (1.2, −4.6, 1)
    np.testing.assert_allclose(ctl(s, 2), [[1 + 2.1, 1.7, 0.5], [1 + 0.6, -2.3, 0.5]])


def crashes(controller: str, config: SimConfig) -> float:
    trials = run_trials(load_controller(controller), load_map("baseline"), config, 0, 5)
    return float(np.mean([r.crashes for r in trials]))


EARLIER = SimConfig(
    max_speed=1.0, zeta="capped-acceleration", center_sign="toward", obstacle_sense="surface"
)


def test_with_the_earlier_readings_unit_urges_crash_less_than_the_literal_reading():
    """docs/model.md §8: written literally the target term swamps avoidance; with unit urges
    the weights "minimize crashing" as the thesis says they were chosen to — on the earlier
    model (fidelity.md: on the printed readings they no longer do)."""
    assert crashes("handcoded-unit", EARLIER) < crashes("handcoded", EARLIER) - 3


def test_equation_13_s_printed_sign_crashes_the_literal_controller_less():
    """docs/model.md §8: centring away from the far neighbours, as equation 13 prints it,
    spreads the literal controller's swarm, which converges on each target's centre."""
    printed = SimConfig(max_speed=1.0)
    assert (
        crashes("handcoded", printed)
        < crashes("handcoded", printed.replace(center_sign="toward")) - 2
    )
