"""Contact tests of reference, in numpy (kernels/collide.py's oracle): the same rules, with
cone contact decided by alternating projections (reference/contact.py) instead of GJK."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from simulator.inputs import Body, Solids
from simulator.kernels.types import Array
from simulator.reference import contact
from simulator.reference.geometry import closest_static, swept_solid

GROUND, OBSTACLE, VEHICLE = 1, 2, 3


def cone_ends(
    x: np.ndarray, v: np.ndarray, body: Body, rows: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The cones of ``rows`` (x and v theirs): tips ahead, base centres behind."""
    unit = v * (1.0 / np.linalg.norm(v, axis=-1, keepdims=True))
    tip, base = _of(body, rows, 0, body.tip), _of(body, rows, 1, body.base)
    return x + unit * tip[:, None], x - unit * base[:, None]


def _of(body: Body, rows: np.ndarray, column: int, value: float) -> np.ndarray:
    """Each row's cone measure (tip, base, radius, bound: body.kinds' columns), or value."""
    if len(body.kinds) == 0:
        return np.full(len(rows), value)
    return body.kinds[rows % len(body.kinds), column]


def static_contacts(
    last: Array,
    now: Array,
    vel: Array,
    testing: Array,
    body: Body,
    solids: Solids,
    static_dist: Array,
    cause: Array,
) -> None:
    rows = np.flatnonzero(testing)
    d_now = closest_static(now[rows], solids)[1]
    d_last = static_dist[rows].copy()
    static_dist[rows] = d_now
    step = np.linalg.norm(now[rows] - last[rows], axis=1)
    near = rows[d_last - step <= contact.TOUCH]
    if len(near):
        gap, which = swept_solid(last[near], now[near], solids)
        crossed = gap <= contact.TOUCH
        cause[near[crossed]] = np.where((which[crossed] == 0) & solids.ground, GROUND, OBSTACLE)
    candidates = rows[(d_now <= _of(body, rows, 3, body.bound)) & (cause[rows] == 0)]
    for s, shapes in enumerate(_solid_shapes(solids)):
        open_rows = candidates[cause[candidates] == 0]
        centre_gap = _centre_gap(now[open_rows], solids, s)
        tested = open_rows[centre_gap <= _of(body, open_rows, 3, body.bound)]
        if not len(tested):
            continue
        tip, base = cone_ends(now[tested], vel[tested], body, tested)
        cones = contact.cones(tip, base, _of(body, tested, 2, body.radius))
        hit = contact.touching(cones, shapes(len(tested)))
        cause[tested[hit]] = GROUND if s == 0 and solids.ground else OBSTACLE


def pair_contacts(
    now: Array,
    vel: Array,
    testing: Array,
    body: Body,
    both: bool,
    first: Array,
    second: Array,
    cause: Array,
) -> None:
    a, b = first, second
    static = (cause == GROUND) | (cause == OBSTACLE)
    gap2 = np.einsum("mc,mc->m", now[b] - now[a], now[b] - now[a])
    keep = testing[a] & testing[b] & ~static[a] & ~static[b] & (gap2 <= (2 * body.bound) ** 2)
    a, b = a[keep], b[keep]
    if not len(a):
        return
    tip_a, base_a = cone_ends(now[a], vel[a], body, a)
    tip_b, base_b = cone_ends(now[b], vel[b], body, b)
    hit = contact.touching(
        contact.cones(tip_a, base_a, _of(body, a, 2, body.radius)),
        contact.cones(tip_b, base_b, _of(body, b, 2, body.radius)),
    )
    cause[a[hit]] = VEHICLE
    if both:
        cause[b[hit]] = VEHICLE


def touching_rows(
    pos: Array, vel: Array, body: Body, solids: Solids, first: Array, second: Array
) -> Array:
    rows = len(pos)
    cause = np.zeros(rows, np.int64)
    testing = np.ones(rows, bool)
    static_contacts(pos, pos, vel, testing, body, solids, np.full(rows, np.inf), cause)
    later = np.zeros(rows, np.int64)
    pair_contacts(pos, vel, testing, body, False, second, first, later)
    return (cause > 0) | (later > 0)


def _solid_shapes(solids: Solids) -> Iterator[Callable[[int], contact.Shapes]]:
    """One factory per solid, in order (boxes, then spheres): rows of that solid."""
    for lo, hi in zip(solids.box_min, solids.box_max, strict=True):
        yield _box_rows(lo, hi)
    for c, r in zip(solids.sphere_center, solids.sphere_radius, strict=True):
        yield _ball_rows(c, float(r))


def _box_rows(lo: np.ndarray, hi: np.ndarray) -> Callable[[int], contact.Shapes]:
    def rows(count: int) -> contact.Shapes:
        return contact.boxes(np.broadcast_to(lo, (count, 3)), np.broadcast_to(hi, (count, 3)))

    return rows


def _ball_rows(centre: np.ndarray, radius: float) -> Callable[[int], contact.Shapes]:
    def rows(count: int) -> contact.Shapes:
        return contact.balls(np.broadcast_to(centre, (count, 3)), np.full(count, radius))

    return rows


def _centre_gap(points: np.ndarray, solids: Solids, s: int) -> np.ndarray:
    boxes = len(solids.box_min)
    if s < boxes:
        return np.linalg.norm(
            points - np.clip(points, solids.box_min[s], solids.box_max[s]), axis=1
        )
    c, r = solids.sphere_center[s - boxes], solids.sphere_radius[s - boxes]
    return np.maximum(np.linalg.norm(points - c, axis=1) - r, 0.0)
