"""docs/model.md §5 step 3 by hand, for each reading of ζ (equation 15 as printed, the velocity
set at once, the earlier capped acceleration), on the kernel and on its numpy reference, and
the two against each other."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simulator.config import SimConfig
from simulator.inputs import ZETA_RULES, build_inputs
from simulator.kernels import dynamics as compiled
from simulator.reference import dynamics as reference
from tests.simulator.conftest import make_map

WORLD = make_map([(0, 0, 10)])


def motion(**changes):
    """dt 0.05, a_max 2, turn 0.25 rad, speeds [1, 2], ζ as printed unless changed."""
    return build_inputs(SimConfig(**changes), WORLD).motion


EQ15, VELOCITY = motion(), motion(zeta="eq15-velocity")
CAPPED = motion(zeta="capped-acceleration")
CAPPED_FREE = motion(zeta="capped-acceleration", max_accel=1000.0)
LIVE = np.array([True])
C, S = math.cos(0.25), math.sin(0.25)
# (0, 5, 0) turned to the limit and clamped to 2 is 1.06 from (1, 0, 0): moved back to 1 from it
_CHORD = np.array([2 * C - 1, 2 * S, 0])
BACK_ALONG_THE_CHORD = tuple(np.array([1, 0, 0]) + _CHORD / np.linalg.norm(_CHORD))


@pytest.fixture(params=[compiled, reference], ids=["kernel", "reference"])
def rule(request):
    return request.param


def one(rule, v0, v1, motion=EQ15):
    out = np.empty((1, 3))
    rule.constrain_all(np.array([v0], float), np.array([v1], float), motion, out, LIVE)
    return out[0]


def angle(a, b):
    cos = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.acos(min(1.0, max(-1.0, cos)))


BAD_V1 = [
    ((1, 0, 0), (np.nan, 0, 0), (1, 0, 0), "non-finite v1 keeps v0"),
    ((1, 0, 0), (np.inf, 1, 0), (1, 0, 0), "infinite v1 keeps v0"),
    ((1.5, 0, 0), (0, 0, 0), (1.5, 0, 0), "zero v1 keeps v0"),
]


@pytest.mark.parametrize(
    ("v0", "v1", "expected", "why"),
    [
        ((1, 0, 0), (1.5, 0, 0), (1.05, 0, 0), "v2 = v1: v = 1 + 2·0.5·0.05"),
        ((1, 0, 0), (10, 0, 0), (1.1, 0, 0), "‖v2‖ clamped to 2: v = 1 + 2·1·0.05"),
        ((2, 0, 0), (5, 0, 0), (2, 0, 0), "v2 = v0 = v_max: no change"),
        ((1, 0, 0), (0.1, 0, 0), (1, 0, 0), "‖v2‖ clamped up to v_min = ‖v0‖: no change"),
        ((1, 0, 0), (1e308, 0, 0), (1.1, 0, 0), "huge finite v1: clamped along its direction"),
        ((1, 0, 0), (0, 1, 0), (1 - 0.1 * (1 - C), 0.1 * S, 0), "v2 turned to the limit"),
        *BAD_V1,
    ],
)
def test_eq15_by_hand(rule, v0, v1, expected, why):
    expected = np.array(expected, float)
    speed = min(max(np.linalg.norm(expected), 1.0), 2.0)
    expected *= speed / np.linalg.norm(expected)  # the flown speed clamped into [1, 2]
    np.testing.assert_allclose(one(rule, v0, v1), expected, atol=1e-12, err_msg=why)


@pytest.mark.parametrize(
    ("v0", "v1", "expected", "why"),
    [
        ((1, 0, 0), (1.5, 0, 0), (1.5, 0, 0), "within every limit: v = v1"),
        ((1, 0, 0), (10, 0, 0), (2, 0, 0), "‖v1‖ clamped to v_max; ‖v2 − v0‖ = 1 = a_max / 2"),
        ((1, 0, 0), (0, 1, 0), (C, S, 0), "turned by exactly the limit"),
        ((1, 0, 0), (0, 5, 0), BACK_ALONG_THE_CHORD, "turned, length 2, then 2‖v2 − v0‖ = a_max"),
        ((1, 0, 0), (-1, 0, 0), (C, S, 0), "straight back: any side, by exactly the limit"),
        *BAD_V1,
    ],
)
def test_eq15_velocity_by_hand(rule, v0, v1, expected, why):
    got = one(rule, v0, v1, VELOCITY)
    if why.startswith("straight back"):  # which side is the rule's choice
        assert math.isclose(angle(v0, got), 0.25) and math.isclose(np.linalg.norm(got), 1)
        return
    np.testing.assert_allclose(got, expected, atol=1e-12, err_msg=why)


def test_eq15_acceleration_bound_then_the_speed_rechecked(rule):
    # a_max 0.2: v2 may differ from v0 by 0.1; v1 at the turn limit is 2 sin(0.125) ≈ 0.25
    # away, so v2 moves back along the chord, inside the unit sphere, and is lifted to v_min
    tight = motion(zeta="eq15-velocity", max_accel=0.2)
    got = one(rule, (1, 0, 0), (C, S, 0), tight)
    chord = np.array([C - 1, S, 0])
    w = np.array([1, 0, 0]) + 0.1 * chord / np.linalg.norm(chord)
    np.testing.assert_allclose(got, w / np.linalg.norm(w), atol=1e-12)


@pytest.mark.parametrize("zeta", ["eq15", "eq15-velocity"])
def test_a_u_turn_turns_by_at_most_the_limit_each_step(rule, zeta):
    limits, v = motion(zeta=zeta), np.array([1.3, 0.2, -0.4])
    for _ in range(40):
        new = one(rule, v, -5 * v, limits)  # always straight back
        turn = angle(v, new)
        assert turn <= 0.25 + 1e-12
        if zeta == "eq15-velocity":
            assert math.isclose(turn, 0.25, rel_tol=1e-9)  # the limit binds
        else:  # a = 2 (v2 − v0) over 0.05: a tenth of the way to v2 turned by the limit
            assert 0.01 < turn < 0.25 / 2
        v = new


@pytest.mark.parametrize(
    ("v0", "v1", "expected", "why"),
    [
        ((1, 0, 0), (1.5, 0, 0), (1.05, 0, 0), "a = 2·0.5 = 1 ≤ 2: v = 1 + 1·0.05"),
        ((1, 0, 0), (10, 0, 0), (1.1, 0, 0), "a = 18 capped to 2: v = 1 + 2·0.05"),
        ((2, 0, 0), (5, 0, 0), (2, 0, 0), "v = 2.1 clamped to v_max 2"),
        ((1, 0, 0), (0.1, 0, 0), (1, 0, 0), "v = 1 − 1.8·0.05 = 0.91 clamped to v_min 1"),
        ((1, 0, 0), (1e308, 0, 0), (1.1, 0, 0), "huge finite v1: capped along its direction"),
        ((0, 1, 0), (0, 1, 30), (0, 1, 0.1), "small turn: a = (0,0,60) capped to (0,0,2)"),
        *BAD_V1,
    ],
)
def test_capped_acceleration_by_hand(rule, v0, v1, expected, why):
    np.testing.assert_allclose(one(rule, v0, v1, CAPPED), expected, atol=1e-12, err_msg=why)


def test_capped_turn_limit_rotates_by_exactly_the_limit_keeping_the_length(rule):
    # a = 2·((0,10,0) − (1,0,0)) = (−2, 20, 0), uncapped: v = (0.9, 1, 0), 0.84 rad away
    got = one(rule, (1, 0, 0), (0, 10, 0), CAPPED_FREE)
    length = math.hypot(0.9, 1.0)
    np.testing.assert_allclose(got, (length * C, length * S, 0))


def test_capped_turn_away_from_straight_back_is_still_the_limit(rule):
    # v = (1,0,0) + 2·(−21,0,0)·0.05 = (−1.1, 0, 0): opposite v0, any side will do
    got = one(rule, (1, 0, 0), (-20, 0, 0), CAPPED_FREE)
    assert math.isclose(np.linalg.norm(got), 1.1)
    assert math.isclose(math.acos(got[0] / 1.1), 0.25)


def test_capped_turn_within_the_limit_is_not_changed(rule):
    got = one(rule, (1, 0, 0), (1, 2, 0), CAPPED_FREE)  # v = (1, 0.2, 0): 0.197 rad
    np.testing.assert_allclose(got, (1, 0.2, 0))


def test_capped_turn_limit_never_binds_at_the_models_figures(rule):
    # ‖a‖·dt ≤ 0.1 at a speed ≥ 1: at most asin(0.1) ≈ 0.1 rad a step, against a limit of 0.25
    got = one(rule, (1, 0, 0), (0, 50, 0), CAPPED)
    assert angle((1, 0, 0), got) < 0.101


@pytest.mark.parametrize("limits", [EQ15, VELOCITY, CAPPED], ids=ZETA_RULES)
def test_inputs_are_not_changed(rule, limits):
    v0, v1 = np.array([[1.0, 0, 0]]), np.array([[0.0, 10, 0]])
    rule.constrain_all(v0, v1, limits, np.empty((1, 3)), LIVE)
    np.testing.assert_array_equal(v0, [[1, 0, 0]])
    np.testing.assert_array_equal(v1, [[0, 10, 0]])


finite = st.floats(-50, 50, allow_nan=False)
vectors = st.tuples(finite, finite, finite)


def unit_speed(direction, speed):
    d = np.array(direction)
    return None if np.linalg.norm(d) < 1e-3 else d / np.linalg.norm(d) * speed


@settings(max_examples=200, deadline=None)
@given(vectors, vectors, st.floats(1.0, 2.0))
def test_eq15_v2_keeps_the_three_constraints(direction, v1, speed):
    v0 = unit_speed(direction, speed)
    if v0 is None or not np.any(v1):
        return
    v2 = one(compiled, v0, v1, VELOCITY)
    assert 1.0 - 1e-9 <= np.linalg.norm(v2) <= 2.0 + 1e-9
    assert angle(v0, v2) <= 0.25 + 1e-9
    # 2‖v2 − v0‖ ≤ a_max, unless the speed re-check (the last) lifted v2 to v_min
    lifted = math.isclose(np.linalg.norm(v2), 1.0, rel_tol=1e-12)
    assert 2 * np.linalg.norm(v2 - v0) <= 2.0 + 1e-9 or lifted


@settings(max_examples=200, deadline=None)
@given(vectors, vectors, st.floats(1.0, 2.0), st.sampled_from([EQ15, CAPPED]))
def test_every_flown_velocity_keeps_speed_turn_and_acceleration_limits(
    direction, v1, speed, limits
):
    v0 = unit_speed(direction, speed)
    if v0 is None:
        return
    v = one(compiled, v0, v1, limits)
    assert 1.0 - 1e-9 <= np.linalg.norm(v) <= 2.0 + 1e-9
    assert angle(v0, v) <= 0.25 + 1e-9
    # the acceleration moves v by at most a_max·dt = 0.1; the speed clamp then moves it
    # radially by at most as much again (triangle inequality)
    assert np.linalg.norm(v - v0) <= 2 * 2.0 * 0.05 + 1e-9


@pytest.mark.parametrize("limits", [EQ15, VELOCITY, CAPPED], ids=ZETA_RULES)
def test_kernel_equals_reference_on_random_rows(limits):
    rng = np.random.default_rng(5)
    v0 = rng.normal(size=(2000, 3))
    v0 *= rng.uniform(1, 2, (2000, 1)) / np.linalg.norm(v0, axis=1, keepdims=True)
    v1 = rng.normal(scale=5, size=(2000, 3))
    v1[::7], v1[1::7], v1[2::7] = np.nan, 0.0, 1e308
    v1[3::7] = -v0[3::7]  # straight back
    ours, theirs = v0.copy(), v0.copy()
    live = rng.random(len(v0)) > 0.2
    compiled.constrain_all(v0, v1, limits, ours, live)
    with np.errstate(all="ignore"):
        reference.constrain_all(v0, v1, limits, theirs, live)
    np.testing.assert_array_equal(ours[~live], v0[~live])  # the crashed rows are left alone
    np.testing.assert_allclose(ours, theirs, atol=1e-13)
