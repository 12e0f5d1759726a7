"""docs/model.md §5 step 3 by hand (accel cap, turn limit, speed clamp, bad v1), on the kernel and
on its numpy reference, and the two against each other."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulator.config import SimConfig
from simulator.inputs import build_inputs
from simulator.kernels import dynamics as compiled
from simulator.reference import dynamics as reference
from tests.simulator.conftest import make_map

WORLD = make_map([(0, 0, 10)])
CFG = build_inputs(SimConfig(), WORLD).motion  # dt 0.05, a_max 2, turn 0.25 rad, speeds [1, 2]
FREE_ACCEL = build_inputs(SimConfig(max_accel=1000.0), WORLD).motion
LIVE = np.array([True])


@pytest.fixture(params=[compiled, reference], ids=["kernel", "reference"])
def rule(request):
    return request.param


def one(rule, v0, v1, motion=CFG):
    out = np.empty((1, 3))
    rule.constrain_all(np.array([v0], float), np.array([v1], float), motion, out, LIVE)
    return out[0]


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
def test_constraint_by_hand(rule, v0, v1, expected, why):
    np.testing.assert_allclose(one(rule, v0, v1), expected, atol=1e-12, err_msg=why)


def test_turn_limit_rotates_by_exactly_the_limit_keeping_the_length(rule):
    # a = 2·((0,10,0) − (1,0,0)) = (−2, 20, 0), uncapped: v = (0.9, 1, 0), 0.84 rad away
    got = one(rule, (1, 0, 0), (0, 10, 0), FREE_ACCEL)
    length = math.hypot(0.9, 1.0)
    np.testing.assert_allclose(got, (length * math.cos(0.25), length * math.sin(0.25), 0))


def test_turn_away_from_straight_back_is_still_the_limit(rule):
    # v = (1,0,0) + 2·(−21,0,0)·0.05 = (−1.1, 0, 0): opposite v0, any side will do
    got = one(rule, (1, 0, 0), (-20, 0, 0), FREE_ACCEL)
    assert math.isclose(np.linalg.norm(got), 1.1)
    assert math.isclose(math.acos(got[0] / 1.1), 0.25)


def test_a_turn_within_the_limit_is_not_changed(rule):
    got = one(rule, (1, 0, 0), (1, 2, 0), FREE_ACCEL)  # v = (1, 0.2, 0): 0.197 rad
    np.testing.assert_allclose(got, (1, 0.2, 0))


def test_inputs_are_not_changed(rule):
    v0, v1 = np.array([[1.0, 0, 0]]), np.array([[0.0, 10, 0]])
    rule.constrain_all(v0, v1, CFG, np.empty((1, 3)), LIVE)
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
    v = one(compiled, v0, v1)
    assert 1.0 - 1e-9 <= np.linalg.norm(v) <= 2.0 + 1e-9
    cos = np.dot(v0, v) / (np.linalg.norm(v0) * np.linalg.norm(v))
    assert math.acos(min(1.0, cos)) <= 0.25 + 1e-9
    # the capped acceleration moves v by at most a_max·dt = 0.1; the speed clamp then moves
    # it radially by at most as much again (triangle inequality)
    assert np.linalg.norm(v - v0) <= 2 * 2.0 * 0.05 + 1e-9


def test_kernel_equals_reference_on_random_rows():
    rng = np.random.default_rng(5)
    v0 = rng.normal(size=(2000, 3))
    v0 *= rng.uniform(1, 2, (2000, 1)) / np.linalg.norm(v0, axis=1, keepdims=True)
    v1 = rng.normal(scale=5, size=(2000, 3))
    v1[::7], v1[1::7], v1[2::7] = np.nan, 0.0, 1e308
    ours, theirs = v0.copy(), v0.copy()
    live = rng.random(len(v0)) > 0.2
    compiled.constrain_all(v0, v1, CFG, ours, live)
    with np.errstate(all="ignore"):
        reference.constrain_all(v0, v1, CFG, theirs, live)
    np.testing.assert_array_equal(ours[~live], v0[~live])  # the crashed rows are left alone
    np.testing.assert_allclose(ours, theirs, atol=1e-13)
