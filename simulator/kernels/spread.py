"""One step's C and D terms of a group of vehicles (docs/model.md §7): the swarm's on every
mission, each team's on a guard mission. Written once for both, so that a team's C and D
are the swarm's rule over its own vehicles."""

from __future__ import annotations

import math

from numba import njit

from simulator.kernels.types import Array


@njit(cache=True, inline="always")
def spread_sums(
    pos: Array,
    alive: Array,
    aim: Array,
    k: int,
    which: Array,
    team: int,
    size: int,
    over_all: bool,
    with_d: bool,
) -> tuple[int, float, float]:
    """Trial k's live vehicles of ``team`` (every vehicle when team < 0; ``size`` of them in
    all): how many, and the sums of ‖p_i − their centre‖ and (``with_d``) ‖p_i − aim_i‖,
    each weighted by a vehicle's part of the mean: 1 / the live, or with ``over_all`` 1 /
    ``size``, the gone adding 0. (0, 0, 0) when none of them is live."""
    count = 0
    for i in range(alive.shape[1]):
        count += alive[k, i] and (team < 0 or which[i] == team)
    if count == 0:
        return 0, 0.0, 0.0
    share = 1.0 / count
    cx, cy, cz = 0.0, 0.0, 0.0
    for i in range(alive.shape[1]):
        if alive[k, i] and (team < 0 or which[i] == team):
            cx += share * pos[k, i, 0]
            cy += share * pos[k, i, 1]
            cz += share * pos[k, i, 2]
    part = 1.0 / size if over_all else share  # a vehicle's part of a mean
    c_sum, d_sum = 0.0, 0.0
    for i in range(alive.shape[1]):
        if alive[k, i] and (team < 0 or which[i] == team):
            x, y, z = pos[k, i, 0], pos[k, i, 1], pos[k, i, 2]
            c_sum += part * math.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2)
            if with_d:
                tx, ty, tz = aim[k, i, 0], aim[k, i, 1], aim[k, i, 2]
                d_sum += part * math.sqrt((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
    return count, c_sum, d_sum
