"""Exact contact between the real shapes (docs/model.md §6): cones, boxes and spheres, by GJK.

A vehicle is a cone: the convex hull of its tip and its base disc. Two convex shapes touch
when their Minkowski difference A − B holds the origin; GJK (Gilbert, Johnson and Keerthi
1988) walks a simplex of that difference toward the origin using only the shapes' support
points, so each shape needs one function: its farthest point in a direction. The distance
returned is an upper bound that converges to the true one; ``stop_above`` ends the walk as
soon as a separating plane proves the gap larger (the crash test needs no more).

Points are 3-tuples of floats throughout: numba keeps them in registers, where small
arrays would be allocated per call. reference/contact.py finds the same distances by
alternating projections, an unrelated method; tests also hold both to pybullet's meshes.
"""

from __future__ import annotations

import math

from numba import njit

from simulator.inputs import Body
from simulator.kernels.types import Simplex, Vec3

CONE, BOX, POINT = (
    0,
    1,
    2,
)  # shape kinds: (a, b, r) = (tip, base centre, radius) / (lo, hi, 0) / (c, c, 0)
TOUCH = 1e-9  # shapes closer than this touch: far below any figure, far above rounding
CAPSULE_MARGIN = 1e-6  # the capsule test proves a gap above this: far above GJK's TOUCH
_MAX_ITERATIONS = 128
_REL_GAP = 1e-10  # converged when the bounds on the distance agree to this share


@njit(inline="always")
def _sub(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(inline="always")
def _add(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(inline="always")
def _scale(a: Vec3, f: float) -> Vec3:
    return (a[0] * f, a[1] * f, a[2] * f)


@njit(inline="always")
def _dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(inline="always")
def _cross(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True)
def support(kind: int, a: Vec3, b: Vec3, r: float, d: Vec3) -> Vec3:
    """The shape's farthest point in direction d."""
    if kind == BOX:
        return (
            b[0] if d[0] >= 0 else a[0],
            b[1] if d[1] >= 0 else a[1],
            b[2] if d[2] >= 0 else a[2],
        )
    if kind == POINT:
        return a
    axis = _sub(a, b)  # cone: base centre b toward tip a
    length = math.sqrt(_dot(axis, axis))
    rim = b
    if length > 0:
        unit = _scale(axis, 1.0 / length)
        side = _sub(d, _scale(unit, _dot(d, unit)))
        side = _sub(side, _scale(unit, _dot(side, unit)))  # again: d near the axis cancels
        size = math.sqrt(_dot(side, side))
        if size > 1e-12 * math.sqrt(_dot(d, d)):  # else the whole base faces d: its centre
            rim = _add(b, _scale(side, r / size))
    return a if _dot(d, a) >= _dot(d, rim) else rim


@njit(cache=True)
def distance(
    kind_a: int,
    a0: Vec3,
    a1: Vec3,
    ra: float,
    kind_b: int,
    b0: Vec3,
    b1: Vec3,
    rb: float,
    stop_above: float,
) -> float:
    """Distance between shape A and shape B (0 when they touch or overlap); once a gap
    larger than ``stop_above`` is proved, that proved lower bound is returned instead."""
    d = _sub(_centre(kind_b, b0, b1), _centre(kind_a, a0, a1))
    if _dot(d, d) == 0:
        d = (1.0, 0.0, 0.0)
    w = _sub(support(kind_a, a0, a1, ra, d), support(kind_b, b0, b1, rb, _scale(d, -1.0)))
    s0, s1, s2, s3 = w, w, w, w
    size, v = 1, w
    for _ in range(_MAX_ITERATIONS):
        vv = _dot(v, v)
        if vv <= TOUCH * TOUCH:
            return 0.0
        minus = _scale(v, -1.0)
        w = _sub(support(kind_a, a0, a1, ra, minus), support(kind_b, b0, b1, rb, v))
        vw = _dot(v, w)
        if vw > 0 and vw * vw > stop_above * stop_above * vv:
            return vw / math.sqrt(vv)  # a separating plane: the gap is at least this
        if vv - vw <= _REL_GAP * vv:
            return math.sqrt(vv)
        s0, s1, s2, s3, size, v = _reduce(s0, s1, s2, s3, size, w)
        if size == 4:
            return 0.0  # the simplex encloses the origin
    return math.sqrt(_dot(v, v))


@njit(inline="always")
def _centre(kind: int, a: Vec3, b: Vec3) -> Vec3:
    return _scale(_add(a, b), 0.5)


@njit(cache=True)
def _reduce(s0: Vec3, s1: Vec3, s2: Vec3, s3: Vec3, size: int, w: Vec3) -> Simplex:
    """Add w to the simplex, then keep the least sub-simplex holding its point nearest the
    origin; returns that simplex (padded), its size and the nearest point."""
    if size == 1:
        return _segment(w, s0)
    if size == 2:
        return _triangle(w, s0, s1)
    return _tetrahedron(w, s0, s1, s2)


@njit(cache=True)
def _segment(a: Vec3, b: Vec3) -> Simplex:
    ab = _sub(b, a)
    t = -_dot(a, ab)
    denom = _dot(ab, ab)
    if t <= 0 or denom == 0:
        return a, a, a, a, 1, a
    if t >= denom:
        return b, b, b, b, 1, b
    return a, b, b, b, 2, _add(a, _scale(ab, t / denom))


@njit(cache=True)
def _triangle(a: Vec3, b: Vec3, c: Vec3) -> Simplex:
    """Nearest point of triangle abc to the origin by its Voronoi regions (Ericson 5.1.5)."""
    ab, ac = _sub(b, a), _sub(c, a)
    ap = _scale(a, -1.0)
    d1, d2 = _dot(ab, ap), _dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return a, a, a, a, 1, a
    bp = _scale(b, -1.0)
    d3, d4 = _dot(ab, bp), _dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return b, b, b, b, 1, b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        t = d1 / (d1 - d3) if d1 > d3 else 0.0  # equal: a and b coincide
        return a, b, b, b, 2, _add(a, _scale(ab, t))
    cp = _scale(c, -1.0)
    d5, d6 = _dot(ab, cp), _dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return c, c, c, c, 1, c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        t = d2 / (d2 - d6) if d2 > d6 else 0.0
        return a, c, c, c, 2, _add(a, _scale(ac, t))
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        span = (d4 - d3) + (d5 - d6)
        t = (d4 - d3) / span if span > 0 else 0.0
        return b, c, c, c, 2, _add(b, _scale(_sub(c, b), t))
    total = va + vb + vc
    if total == 0:  # a degenerate (flat) triangle: its nearest edge will do
        return _segment(a, b) if _dot(ab, ab) >= _dot(ac, ac) else _segment(a, c)
    v, u = vb / total, vc / total
    return a, b, c, c, 3, _add(a, _add(_scale(ab, v), _scale(ac, u)))


@njit(cache=True)
def _tetrahedron(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Simplex:
    """Nearest point of tetrahedron abcd to the origin: the origin inside gives size 4,
    else the nearest of the faces whose plane has the origin outside (Ericson 5.1.6)."""
    best = (a, a, a, a, 1, a)
    best_d = math.inf
    inside = True
    for face in range(4):
        p, q, s, opposite = (
            (a, b, c, d) if face == 0 else (a, c, d, b) if face == 1 else
            (a, d, b, c) if face == 2 else (b, d, c, a)
        )  # fmt: skip
        normal = _cross(_sub(q, p), _sub(s, p))
        origin_side = -_dot(normal, p)
        other_side = _dot(normal, _sub(opposite, p))
        flat = other_side * other_side <= 1e-24 * _dot(normal, normal) * _scale_sq(p, q, s)
        if flat or origin_side * other_side < 0:
            inside = False
            found = _triangle(p, q, s)
            gap = _dot(found[5], found[5])
            if gap < best_d:
                best, best_d = found, gap
    if inside:
        return a, b, c, d, 4, (0.0, 0.0, 0.0)
    return best


@njit(inline="always")
def _scale_sq(p: Vec3, q: Vec3, s: Vec3) -> float:
    e1, e2 = _sub(q, p), _sub(s, p)
    return max(_dot(e1, e1), _dot(e2, e2), 1e-300)


@njit(cache=True)
def cone_ends(x: Vec3, v: Vec3, body: Body) -> tuple[Vec3, Vec3]:
    """A vehicle's cone: its tip ahead of the position x along the velocity v, and its
    base centre behind it (the velocity is never zero: speed ≥ min_speed > 0)."""
    return cone_ends_at(x, v, body.tip, body.base)


@njit(cache=True)
def cone_ends_at(x: Vec3, v: Vec3, tip: float, base: float) -> tuple[Vec3, Vec3]:
    """:func:`cone_ends` of a cone ``tip`` ahead of its position and ``base`` behind."""
    speed = math.sqrt(_dot(v, v))
    unit = _scale(v, 1.0 / speed)
    return _add(x, _scale(unit, tip)), _sub(x, _scale(unit, base))


@njit(cache=True)
def cones_touch(
    tip_a: Vec3, base_a: Vec3, tip_b: Vec3, base_b: Vec3, radius_a: float, radius_b: float
) -> bool:
    """GJK's verdict, unless the cones' capsules already prove them apart (most pairs
    within the bounding spheres' reach are: a cone is long and thin). Each cone has its
    own base radius (vehicles of different kinds)."""
    if _capsules_apart(tip_a, base_a, tip_b, base_b, radius_a + radius_b):
        return False
    gap = distance(CONE, tip_a, base_a, radius_a, CONE, tip_b, base_b, radius_b, TOUCH)
    return gap <= TOUCH


@njit(inline="always")
def _capsules_apart(tip_a: Vec3, base_a: Vec3, tip_b: Vec3, base_b: Vec3, reach: float) -> bool:
    """True only when a plane proves the cones more than CAPSULE_MARGIN apart: every point
    of a cone lies within its radius of its axis, so a plane that keeps the two axes more
    than ``reach`` (the two radii) apart separates them. The plane is normal to the axes'
    nearest points (Ericson 2005, 5.1.9); however those points round, the plane proves
    only what it proves, so the verdict is GJK's whenever this returns False."""
    d1, d2, r = _sub(base_a, tip_a), _sub(base_b, tip_b), _sub(tip_a, tip_b)
    a, e, f = _dot(d1, d1), _dot(d2, d2), _dot(d2, r)
    if not (a > 0 and e > 0):
        return False
    b, c = _dot(d1, d2), _dot(d1, r)
    denom = a * e - b * b
    s = min(max((b * f - c * e) / denom, 0.0), 1.0) if denom > 0 else 0.0
    t = (b * s + f) / e
    if t < 0:
        t, s = 0.0, min(max(-c / a, 0.0), 1.0)
    elif t > 1:
        t, s = 1.0, min(max((b - c) / a, 0.0), 1.0)
    n = _sub(_add(tip_a, _scale(d1, s)), _add(tip_b, _scale(d2, t)))  # from B's axis to A's
    size = math.sqrt(_dot(n, n))
    low_a = min(_dot(n, tip_a), _dot(n, base_a))
    high_b = max(_dot(n, tip_b), _dot(n, base_b))
    return size > 0 and low_a - high_b > (reach + CAPSULE_MARGIN) * size


@njit(inline="always")
def cone_touches_box(tip: Vec3, base: Vec3, radius: float, lo: Vec3, hi: Vec3) -> bool:
    return distance(CONE, tip, base, radius, BOX, lo, hi, 0.0, TOUCH) <= TOUCH


@njit(inline="always")
def cone_touches_ball(
    tip: Vec3, base: Vec3, radius: float, centre: Vec3, ball_radius: float
) -> bool:
    """A ball is a point with a margin."""
    gap = distance(CONE, tip, base, radius, POINT, centre, centre, 0.0, ball_radius + TOUCH)
    return gap <= ball_radius + TOUCH
