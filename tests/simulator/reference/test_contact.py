"""The oracle's own tests: exact projections, and bounds that hold the true distance."""

import numpy as np
import pytest

from simulator.reference import contact as ref

R, H = 0.1, 0.8


def a_cone(rng):
    tip = rng.uniform(-1, 1, 3)
    axis = rng.normal(size=3)
    return tip, tip - H * axis / np.linalg.norm(axis)


def test_cone_projection_is_exact():
    """y is the point of a convex set nearest x exactly when no point of the set lies
    beyond the plane through y normal to x − y: support(x − y) = (x − y)·y."""
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(300):
        tip, base = a_cone(rng)
        cone = ref.cones(tip[None], base[None], R)
        x = rng.uniform(-1.5, 1.5, (1, 3))
        y = cone.project(x, np.array([0]))
        d = x - y
        if np.linalg.norm(d) < 1e-9:
            continue  # x inside
        beyond = cone.support(d, np.array([0]))[0] - (d @ y[0])[0]
        worst = max(worst, beyond / np.linalg.norm(d))
    assert worst < 1e-12


@pytest.mark.parametrize(
    ("x", "expected"),
    [
        ((0, 0, 1.0), 0.6),  # on the axis beyond the tip (tip at z = 0.4)
        ((0, 0, -0.7), 0.3),  # on the axis behind the base (base at z = −0.4)
        ((0.5, 0, -0.4), 0.4),  # beside the base's rim, in its plane
        ((0.05, 0, 0.0), 0.0),  # inside (radius 0.05 at the middle)
    ],
)
def test_cone_to_point_by_hand(x, expected):
    cone = ref.cones(np.array([[0, 0, 0.4]]), np.array([[0, 0, -0.4]]), R)
    point = np.array([x], float)
    got = np.linalg.norm(point - cone.project(point, np.array([0])))
    assert got == pytest.approx(expected, abs=1e-12)


def test_bounds_hold_the_distance_of_two_balls():
    rng = np.random.default_rng(1)
    c1, c2 = rng.uniform(-1, 1, (50, 3)), rng.uniform(-1, 1, (50, 3))
    r1, r2 = rng.uniform(0.1, 0.5, 50), rng.uniform(0.1, 0.5, 50)
    lower, upper = ref.bounds(ref.balls(c1, r1), ref.balls(c2, r2))
    exact = np.maximum(np.linalg.norm(c1 - c2, axis=1) - r1 - r2, 0)
    assert (lower <= exact + 1e-12).all() and (exact <= upper + 1e-12).all()
    np.testing.assert_allclose(upper, exact, atol=1e-11)


def test_touching_is_settled_without_the_full_distance():
    cone = ref.cones(np.array([[0, 0, 0.4], [0, 0, 0.4]]), np.array([[0, 0, -0.4]] * 2), R)
    box = ref.boxes(
        np.array([[-1, -1, -2.0], [-1, -1, -2.0]]), np.array([[1, 1, -0.3], [1, 1, -0.45]])
    )
    np.testing.assert_array_equal(ref.touching(cone, box), [True, False])
