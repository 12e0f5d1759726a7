"""Cone contact by GJK against two unrelated oracles: alternating projections (the
reference) and pybullet's closest points between the real cone meshes."""

import math

import numpy as np
import pybullet as p
import pytest

from simulator.kernels import contact as gjk
from simulator.reference import contact as ref

R, H = 0.1, 0.8  # the model's cone (docs/model.md §4)


def random_cones(seed: int, m: int, spread: float = 0.3):
    """m cones of random pose about random centres in a cube of side 2·spread."""
    rng = np.random.default_rng(seed)
    centre = rng.uniform(-spread, spread, (m, 3))
    axis = rng.normal(size=(m, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    return centre + axis * H / 2, centre - axis * H / 2


def kernel_cone_gap(tip_a, base_a, tip_b, base_b):
    return np.array([
        gjk.distance(gjk.CONE, tuple(ta), tuple(ba), R, gjk.CONE, tuple(tb), tuple(bb), R, np.inf)
        for ta, ba, tb, bb in zip(tip_a, base_a, tip_b, base_b, strict=True)
    ])  # fmt: skip


def test_cone_distances_equal_the_reference_in_random_poses():
    (tip_a, base_a), (tip_b, base_b) = random_cones(1, 300), random_cones(2, 300)
    ours = kernel_cone_gap(tip_a, base_a, tip_b, base_b)
    lower, upper = ref.bounds(ref.cones(tip_a, base_a, R), ref.cones(tip_b, base_b, R))
    assert (upper - lower <= 1e-12).all()  # the oracle settled every case
    assert 30 < (ours == 0).sum() < 270  # touching and apart both well represented
    np.testing.assert_allclose(ours, upper, atol=1e-8)
    assert ((ours <= gjk.TOUCH) == (upper <= gjk.TOUCH)).all()


@pytest.mark.parametrize(("radius_a", "radius_b"), [(0.05, 0.3), (0.3, 0.02)])
def test_cones_of_two_radii_touch_as_the_reference_says(radius_a, radius_b):
    """Vehicles of different kinds (issue 22): each cone its own base radius, in the
    capsule proof and in GJK, against the reference's alternating projections."""
    (tip_a, base_a), (tip_b, base_b) = random_cones(7, 400), random_cones(8, 400)
    quick = [gjk.cones_touch(tuple(a), tuple(b), tuple(c), tuple(d), radius_a, radius_b)
             for a, b, c, d in zip(tip_a, base_a, tip_b, base_b, strict=True)]  # fmt: skip
    theirs = ref.touching(ref.cones(tip_a, base_a, radius_a), ref.cones(tip_b, base_b, radius_b))
    np.testing.assert_array_equal(quick, theirs)
    same = [gjk.cones_touch(tuple(a), tuple(b), tuple(c), tuple(d), R, R)
            for a, b, c, d in zip(tip_a, base_a, tip_b, base_b, strict=True)]  # fmt: skip
    assert quick != same and 0 < sum(quick) < len(quick)  # the radii mattered


def test_cone_touch_test_stops_early_with_the_same_answer():
    (tip_a, base_a), (tip_b, base_b) = random_cones(3, 300), random_cones(4, 300)
    full = kernel_cone_gap(tip_a, base_a, tip_b, base_b) <= gjk.TOUCH
    quick = [gjk.cones_touch(tuple(a), tuple(b), tuple(c), tuple(d), R, R)
             for a, b, c, d in zip(tip_a, base_a, tip_b, base_b, strict=True)]  # fmt: skip
    np.testing.assert_array_equal(quick, full)
    np.testing.assert_array_equal(quick, ref.touching(ref.cones(tip_a, base_a, R),
                                                      ref.cones(tip_b, base_b, R)))  # fmt: skip


def near_parallel_cones(seed: int, m: int):
    """Pairs of cones side by side, their axes a hair from parallel, gaps about 2·R: the
    case where the axes' nearest points are worst conditioned."""
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=(m, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    other = axis + rng.normal(scale=1e-9, size=(m, 3))
    other /= np.linalg.norm(other, axis=1, keepdims=True)
    side = np.cross(axis, rng.normal(size=(m, 3)))
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    centre = rng.uniform(-50, 50, (m, 3))
    shift = centre + side * rng.uniform(0.17, 0.23, (m, 1)) + axis * rng.uniform(-0.2, 0.2, (m, 1))
    return (centre + axis * H / 2, centre - axis * H / 2), (shift + other * H / 2,
                                                            shift - other * H / 2)  # fmt: skip


@pytest.mark.parametrize("case", ["random, spread", "near parallel"])
def test_the_capsule_proof_leaves_every_verdict_to_gjk(case):
    """cones_touch skips GJK where the capsules around the axes prove a gap: it must give
    GJK's verdict in every case, and skip it in most separated ones."""
    if case == "near parallel":
        (tip_a, base_a), (tip_b, base_b) = near_parallel_cones(7, 400)
    else:
        (tip_a, base_a), (tip_b, base_b) = random_cones(5, 600, 0.6), random_cones(6, 600, 0.6)
    gaps = kernel_cone_gap(tip_a, base_a, tip_b, base_b)
    cases = [tuple(map(tuple, c)) for c in zip(tip_a, base_a, tip_b, base_b, strict=True)]
    quick = np.array([gjk.cones_touch(*c, R, R) for c in cases])
    proved = np.array([gjk._capsules_apart(*c, 2 * R) for c in cases])
    np.testing.assert_array_equal(quick, gaps <= gjk.TOUCH)
    assert (gaps[proved] > gjk.CAPSULE_MARGIN).all()  # a proof is never wrong
    assert 0.3 < proved.sum() / (gaps > 0.01).sum() <= 1  # and it is often given
    assert 20 < (gaps <= gjk.TOUCH).sum() < len(gaps) - 20  # touching and apart both there


def test_cone_to_box_and_ball_distances_equal_the_reference():
    tip, base = random_cones(5, 200, spread=0.8)
    lo, hi = np.array([-0.5, -1.0, -0.2]), np.array([0.5, -0.4, 0.8])
    centre, radius = np.array([0.3, 0.6, -0.4]), 0.35
    box_gap = [gjk.distance(gjk.CONE, tuple(t), tuple(b), R, gjk.BOX, tuple(lo), tuple(hi), 0.0,
                            np.inf) for t, b in zip(tip, base, strict=True)]  # fmt: skip
    ball_gap = [max(gjk.distance(gjk.CONE, tuple(t), tuple(b), R, gjk.POINT, tuple(centre),
                                 tuple(centre), 0.0, np.inf) - radius, 0.0)
                for t, b in zip(tip, base, strict=True)]  # fmt: skip
    m = len(tip)
    ref_box = ref.distance(
        ref.cones(tip, base, R), ref.boxes(np.tile(lo, (m, 1)), np.tile(hi, (m, 1)))
    )
    ref_ball = ref.distance(
        ref.cones(tip, base, R), ref.balls(np.tile(centre, (m, 1)), np.full(m, radius))
    )
    np.testing.assert_allclose(box_gap, ref_box, atol=1e-8)
    np.testing.assert_allclose(ball_gap, ref_ball, atol=1e-8)
    assert 10 < (ref_box == 0).sum() < 190 and 10 < (ref_ball < 1e-9).sum() < 190


def along(x, centre=(0.0, 0.0, 0.0)):
    """A cone along +x (x = 1) or −x (x = −1) about centre."""
    c = np.array(centre, float)
    return tuple(c + x * np.array([H / 2, 0, 0])), tuple(c - x * np.array([H / 2, 0, 0]))


@pytest.mark.parametrize(
    ("b_centre", "b_dir", "gap", "why"),
    [
        # side by side, parallel: the cones' circumscribed spheres (radius 0.412) overlap
        # at 0.25 apart, the cones' bases are 0.05 apart
        ((0, 0.25, 0), 1, 0.05, "two spheres would touch, the cones do not"),
        ((0, 0.19, 0), 1, 0.0, "parallel, bases overlapping"),
        ((0.81, 0, 0), -1, 0.01, "tip to tip, 0.01 apart"),
        ((0.79, 0, 0), -1, 0.0, "tip to tip, overlapping"),
        ((-0.81, 0, 0), -1, 0.01, "base to base, 0.01 apart along the axis"),
        ((0.75, 0, 0), 1, 0.0, "nose in the other's base"),  # tip at 0.4, B's base at 0.35
        ((0.81, 0, 0), 1, 0.01, "nose 0.01 short of the other's base"),
    ],
)
def test_hand_cases(b_centre, b_dir, gap, why):
    tip_a, base_a = along(1)
    tip_b, base_b = along(b_dir, b_centre)
    ours = gjk.distance(gjk.CONE, tip_a, base_a, R, gjk.CONE, tip_b, base_b, R, np.inf)
    theirs = ref.distance(ref.cones(np.array([tip_a]), np.array([base_a]), R),
                          ref.cones(np.array([tip_b]), np.array([base_b]), R))[0]  # fmt: skip
    assert ours == pytest.approx(theirs, abs=1e-9), why
    assert ours == pytest.approx(gap, abs=1e-9), why


def test_a_direction_along_the_axis_gives_a_point_of_the_cone():
    """Regression: a support direction within rounding of the axis once put the base's
    'rim' point off the base plane, and GJK below the true distance."""
    tip, base = (
        (0.3, 0.1, -0.2),
        (0.3 - 0.8 / math.sqrt(3),) * 1 + (0.1 - 0.8 / math.sqrt(3), -0.2 - 0.8 / math.sqrt(3)),
    )
    axis = np.subtract(tip, base)
    for tilt in (0.0, 1e-17, 1e-15, 1e-13, 1e-10):
        d = tuple(-axis + tilt * np.array([1.0, -1.0, 0.0]))
        x = np.array(gjk.support(gjk.CONE, tip, base, R, d))
        along_axis = np.dot(x - base, axis / np.linalg.norm(axis))
        assert abs(along_axis) < 1e-12


# pybullet ---------------------------------------------------------------------------------
SIDES = 96  # the mesh's base polygon: within 0.1·(1 − cos(π/96)) = 5e-5 of the circle
MARGIN = 0.002  # pybullet reports hulls' distances less a collision margin (measured)


@pytest.fixture(scope="module")
def bullet():
    client = p.connect(p.DIRECT)
    angles = np.linspace(0, 2 * np.pi, SIDES, endpoint=False)
    ring = np.stack([np.full(SIDES, -H / 2), R * np.cos(angles), R * np.sin(angles)], 1)
    verts = np.vstack([[H / 2, 0, 0], ring]).tolist()

    def body():
        shape = p.createCollisionShape(p.GEOM_MESH, vertices=verts, physicsClientId=client)
        return p.createMultiBody(0, shape, -1, [0, 0, 0], physicsClientId=client)

    yield client, body(), body()
    p.disconnect(client)


def place(client, body, tip, base):
    from simulator.scene import heading_quaternion

    tip, base = np.array(tip), np.array(base)
    p.resetBasePositionAndOrientation(
        body, ((tip + base) / 2).tolist(), heading_quaternion(tip - base), physicsClientId=client
    )


def test_cone_distances_agree_with_pybullet_meshes(bullet):
    client, a, b = bullet
    (tip_a, base_a), (tip_b, base_b) = random_cones(6, 400), random_cones(7, 400)
    ours = kernel_cone_gap(tip_a, base_a, tip_b, base_b)
    theirs = []
    for ta, ba, tb, bb in zip(tip_a, base_a, tip_b, base_b, strict=True):
        place(client, a, ta, ba)
        place(client, b, tb, bb)
        hits = p.getClosestPoints(a, b, 10.0, physicsClientId=client)
        theirs.append(min(h[8] for h in hits) + MARGIN)
    theirs = np.array(theirs)
    apart, deep = theirs > 3e-3, theirs < -3e-3
    assert apart.sum() > 100 and deep.sum() > 30
    np.testing.assert_allclose(ours[apart], theirs[apart], atol=5e-4)
    assert (ours[deep] == 0).all()
