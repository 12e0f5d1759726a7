"""Compiled contact tests of docs/model.md §6 at one test point of a step, for a whole batch.

A vehicle has crashed when its cone touches a solid, or when its centre's path since the
last test crossed one (no vehicle passes through a solid unseen, whatever the step), or
when its cone touches another vehicle's. A touching pair crashes its lower-indexed
vehicle by default (``body.both_crash``: both). Solids are tested first: a vehicle that
hits the ground at a test takes no other vehicle with it. Causes: 1 ground, 2 obstacle,
3 vehicle (inputs.CAUSES). reference/collide.py is the same in numpy.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.inputs import Body, Solids
from simulator.kernels.contact import (
    TOUCH,
    cone_ends_at,
    cone_touches_ball,
    cone_touches_box,
    cones_touch,
)
from simulator.kernels.geometry import ball_point, box_point, row3, swept_distance
from simulator.kernels.types import Array

GROUND, OBSTACLE, VEHICLE = 1, 2, 3


@njit(cache=True, inline="always")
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
    """Rows in ``testing`` whose cone at ``now`` touches a solid, or whose centre crossed one
    on the way from ``last``, get the solid's cause; static_dist[m] becomes now's distance
    to the nearest solid (it was last's)."""
    box_min, box_max = solids.box_min, solids.box_max
    sph_c, sph_r = solids.sphere_center, solids.sphere_radius
    for m in range(now.shape[0]):
        if not testing[m]:
            continue
        tip_at, base_at, radius, bound = row_cone(body, m)
        x, x0 = row3(now, m), row3(last, m)
        d_now = np.inf
        for s in range(box_min.shape[0]):
            d_now = min(d_now, box_point(x, row3(box_min, s), row3(box_max, s))[3])
        for s in range(sph_r.shape[0]):
            d_now = min(d_now, ball_point(x, row3(sph_c, s), sph_r[s])[3])
        d_last, static_dist[m] = static_dist[m], d_now
        delta = (x[0] - x0[0], x[1] - x0[1], x[2] - x0[2])
        step = math.sqrt(delta[0] ** 2 + delta[1] ** 2 + delta[2] ** 2)
        if d_last - step <= TOUCH:  # near enough for the path to cross a solid
            gap, which = swept_distance(x0, delta, solids)
            if gap <= TOUCH:
                cause[m] = GROUND if which == 0 and solids.ground else OBSTACLE
                continue
        if d_now > bound:
            continue
        tip, base = cone_ends_at(x, row3(vel, m), tip_at, base_at)
        for s in range(box_min.shape[0]):
            lo, hi = row3(box_min, s), row3(box_max, s)
            near = box_point(x, lo, hi)[3] <= bound
            if near and cone_touches_box(tip, base, radius, lo, hi):
                cause[m] = GROUND if s == 0 and solids.ground else OBSTACLE
                break
        if cause[m] > 0:
            continue
        for s in range(sph_r.shape[0]):
            c = row3(sph_c, s)
            near = ball_point(x, c, sph_r[s])[3] <= bound
            if near and cone_touches_ball(tip, base, radius, c, sph_r[s]):
                cause[m] = OBSTACLE
                break


@njit(cache=True, inline="always")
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
    """Pairs of rows in ``testing`` whose cones touch at ``now``: the first of the pair
    crashes (and the second too if ``both``), cause 3, unless a solid took it at this test."""
    reach2 = (2 * body.bound) ** 2
    for p in range(first.shape[0]):
        a, b = first[p], second[p]
        if not (testing[a] and testing[b]) or cause[a] in (GROUND, OBSTACLE):
            continue
        if cause[b] in (GROUND, OBSTACLE):
            continue
        gap2 = (now[b, 0] - now[a, 0]) ** 2 + (now[b, 1] - now[a, 1]) ** 2
        gap2 += (now[b, 2] - now[a, 2]) ** 2
        if gap2 > reach2:
            continue
        ahead_a, behind_a, radius_a, _ = row_cone(body, a)
        ahead_b, behind_b, radius_b, _ = row_cone(body, b)
        tip_a, base_a = cone_ends_at(row3(now, a), row3(vel, a), ahead_a, behind_a)
        tip_b, base_b = cone_ends_at(row3(now, b), row3(vel, b), ahead_b, behind_b)
        if cones_touch(tip_a, base_a, tip_b, base_b, radius_a, radius_b):
            cause[a] = VEHICLE
            if both:
                cause[b] = VEHICLE


@njit(cache=True, inline="always")
def row_cone(body: Body, m: int) -> tuple[float, float, float, float]:
    """Row m's cone, (tip, base, radius, bound): its role's where the roles' cones differ
    (body.kinds), else body's (scalars: no tuple holding an array is rebuilt per row)."""
    kinds = body.kinds
    if kinds.shape[0] == 0:
        return body.tip, body.base, body.radius, body.bound
    k = m % kinds.shape[0]
    return kinds[k, 0], kinds[k, 1], kinds[k, 2], kinds[k, 3]


@njit(cache=True)
def touching_rows(
    pos: Array, vel: Array, body: Body, solids: Solids, first: Array, second: Array
) -> Array:
    """Rows whose cone touches a solid or the cone of a lower row (the start's redraws)."""
    rows = pos.shape[0]
    cause = np.zeros(rows, np.int64)
    testing = np.ones(rows, np.bool_)
    dist = np.full(rows, np.inf)  # no path to cross: only the cones are tested
    static_contacts(pos, pos, vel, testing, body, solids, dist, cause)
    later = np.zeros(rows, np.int64)
    pair_contacts(pos, vel, testing, body, False, second, first, later)  # marks the higher
    return (cause > 0) | (later > 0)
