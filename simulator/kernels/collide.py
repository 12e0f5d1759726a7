"""Compiled contact tests of SPEC §5 step 5 at one test point of a step, for a whole batch.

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

from simulator.kernels.contact import TOUCH, cone_ends, cone_touches_solid, cones_touch
from simulator.kernels.geometry import point_to_solid, solid_count, swept_distance

GROUND, OBSTACLE, VEHICLE = 1, 2, 3


@njit(cache=True)
def static_contacts(last, now, vel, testing, body, solids, static_dist, cause):
    """Rows in ``testing`` whose cone at ``now`` touches a solid, or whose centre crossed one
    on the way from ``last``, get the solid's cause; static_dist[m] becomes now's distance
    to the nearest solid (it was last's)."""
    for m in range(now.shape[0]):
        if not testing[m]:
            continue
        x = (now[m, 0], now[m, 1], now[m, 2])
        d_now = _nearest(x, solids)
        d_last, static_dist[m] = static_dist[m], d_now
        step = math.sqrt((now[m, 0] - last[m, 0]) ** 2 + (now[m, 1] - last[m, 1]) ** 2
                         + (now[m, 2] - last[m, 2]) ** 2)  # fmt: skip
        if d_last - step <= TOUCH:  # near enough for the path to cross a solid
            gap, which = swept_distance(last[m], now[m] - last[m], solids)
            if gap <= TOUCH:
                cause[m] = GROUND if which == 0 else OBSTACLE
                continue
        if d_now > body.bound:
            continue
        tip, base = cone_ends(x, (vel[m, 0], vel[m, 1], vel[m, 2]), body)
        for s in range(solid_count(solids)):
            near = point_to_solid(x[0], x[1], x[2], solids, s)[3] <= body.bound
            if near and cone_touches_solid(tip, base, body.radius, solids, s):
                cause[m] = GROUND if s == 0 else OBSTACLE
                break


@njit(cache=True)
def pair_contacts(now, vel, testing, body, both, first, second, cause):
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
        tip_a, base_a = cone_ends(_row(now, a), _row(vel, a), body)
        tip_b, base_b = cone_ends(_row(now, b), _row(vel, b), body)
        if cones_touch(tip_a, base_a, tip_b, base_b, body.radius):
            cause[a] = VEHICLE
            if both:
                cause[b] = VEHICLE


@njit(cache=True)
def touching_rows(pos, vel, body, solids, first, second):
    """Rows whose cone touches a solid or the cone of a lower row (the start's redraws)."""
    rows = pos.shape[0]
    cause = np.zeros(rows, np.int64)
    testing = np.ones(rows, np.bool_)
    dist = np.full(rows, np.inf)  # no path to cross: only the cones are tested
    static_contacts(pos, pos, vel, testing, body, solids, dist, cause)
    later = np.zeros(rows, np.int64)
    pair_contacts(pos, vel, testing, body, False, second, first, later)  # marks the higher
    return (cause > 0) | (later > 0)


@njit(inline="always")
def _row(a, m):
    return (a[m, 0], a[m, 1], a[m, 2])


@njit(cache=True)
def _nearest(x, solids):
    best = np.inf
    for s in range(solid_count(solids)):
        best = min(best, point_to_solid(x[0], x[1], x[2], solids, s)[3])
    return best
