"""SPEC §5 step 3 against hand computations: accel cap, turn limit, speed clamp, bad v1."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulator.config import SimConfig
from simulator.dynamics import constrain

CFG = SimConfig()  # dt 0.05, a_max 2, turn 0.25 rad, speeds [1, 2]
FREE_ACCEL = SimConfig(max_accel=1000.0)


def one(v0, v1, config=CFG):
    return constrain(np.array([v0], float), np.array([v1], float), config)[0]


@pytest.mark.parametrize(
    ("v0", "v1", "expected", "why"),
    [
        ((1, 0, 0), (1.5, 0, 0), (1.05, 0, 0), "a = 2·0.5 = 1 ≤ 2: v = 1 + 1·0.05"),
        ((1, 0, 0), (10, 0, 0), (1.1, 0, 0), "a = 18 capped to 2: v = 1 + 2·0.05"),
        ((2, 0, 0), (5, 0, 0), (2, 0, 0), "v = 2.1 clamped to v_max 2"),
        ((1, 0, 0), (0.1, 0, 0), (1, 0, 0), "v = 1 − 1.8·0.05 = 0.91 clamped to v_min 1"),
        ((1, 0, 0), (np.nan, 0, 0), (1, 0, 0), "non-finite v1 keeps v0"),
        ((1, 0, 0), (np.inf, 1, 0), (1, 0, 0), "infinite v1 keeps v0"),
        ((1.5, 0, 0), (0, 0, 0), (1.5, 0, 0), "zero v1 keeps v0"),
        ((1, 0, 0), (1e308, 0, 0), (1.1, 0, 0), "huge finite v1: capped along its direction"),
        ((0, 1, 0), (0, 1, 30), (0, 1, 0.1), "small turn: a = (0,0,60) capped to (0,0,2)"),
    ],
)
def test_constraint_by_hand(v0, v1, expected, why):
    np.testing.assert_allclose(one(v0, v1), expected, atol=1e-12, err_msg=why)


def test_turn_limit_rotates_by_exactly_the_limit_keeping_the_length():
    # a = 2·((0,10,0) − (1,0,0)) = (−2, 20, 0), uncapped: v = (0.9, 1, 0), 0.84 rad away
    got = one((1, 0, 0), (0, 10, 0), FREE_ACCEL)
    length = math.hypot(0.9, 1.0)
    np.testing.assert_allclose(got, (length * math.cos(0.25), length * math.sin(0.25), 0))


def test_turn_away_from_straight_back_is_still_the_limit():
    # v = (1,0,0) + 2·(−21,0,0)·0.05 = (−1.1, 0, 0): opposite v0, any side will do
    got = one((1, 0, 0), (-20, 0, 0), FREE_ACCEL)
    assert math.isclose(np.linalg.norm(got), 1.1)
    assert math.isclose(math.acos(got[0] / 1.1), 0.25)


def test_a_turn_within_the_limit_is_not_changed():
    got = one((1, 0, 0), (1, 2, 0), FREE_ACCEL)  # v = (1, 0.2, 0): 0.197 rad
    np.testing.assert_allclose(got, (1, 0.2, 0))


def test_inputs_are_not_changed():
    v0, v1 = np.array([[1.0, 0, 0]]), np.array([[0.0, 10, 0]])
    constrain(v0, v1, CFG)
    np.testing.assert_array_equal(v0, [[1, 0, 0]])
    np.testing.assert_array_equal(v1, [[0, 10, 0]])


finite = st.floats(-50, 50, allow_nan=False)
vectors = st.tuples(finite, finite, finite)


@settings(max_examples=200, deadline=None)
@given(vectors, vectors, st.floats(1.0, 2.0))
def test_every_result_keeps_speed_turn_and_acceleration_limits(direction, v1, speed):
    d = np.array(direction)
    if np.linalg.norm(d) < 1e-3:
        return
    v0 = d / np.linalg.norm(d) * speed
    v = one(v0, v1)
    assert 1.0 - 1e-9 <= np.linalg.norm(v) <= 2.0 + 1e-9
    cos = np.dot(v0, v) / (np.linalg.norm(v0) * np.linalg.norm(v))
    assert math.acos(min(1.0, cos)) <= 0.25 + 1e-9
    # the capped acceleration moves v by at most a_max·dt = 0.1; the speed clamp then moves
    # it radially by at most as much again (triangle inequality)
    assert np.linalg.norm(v - v0) <= 2 * 2.0 * 0.05 + 1e-9
