"""Compiled docs/model.md §5 steps 6–7: targets reached, and each trial's objectives accumulated.

C adds w · mean over live i of ‖p_i − centre‖, D adds w · mean ‖p_i − target_i‖ (w = dt /
0.05; with tally_over "all" the means are over all n vehicles, a crashed one adding 0; the
centre is the live vehicles' either way); reference/tally.py is the same in numpy.
"""

from __future__ import annotations

import math

from numba import njit

from simulator.inputs import Scoring, State, Tally


@njit(cache=True, inline="always")
def reach_targets(state: State, scoring: Scoring) -> None:
    """A live vehicle within the target radius of its current target moves on to the next."""
    pos, alive, reached, targets = state.pos, state.alive, state.reached, scoring.targets
    last = targets.shape[0] - 1
    r2 = scoring.target_radius * scoring.target_radius
    for k in range(alive.shape[0]):
        for i in range(alive.shape[1]):
            g = reached[k, i]
            if alive[k, i] and g <= last:
                d2 = 0.0
                for c in range(3):
                    d2 += (pos[k, i, c] - targets[g, c]) ** 2
                if d2 <= r2:
                    reached[k, i] += 1


@njit(cache=True, inline="always")
def accumulate(state: State, scoring: Scoring, tally: Tally) -> None:
    pos, alive, reached, targets = state.pos, state.alive, state.reached, scoring.targets
    last = targets.shape[0] - 1
    for k in range(alive.shape[0]):
        count = alive[k].sum()
        if count == 0:
            continue
        share = 1.0 / count
        cx, cy, cz = 0.0, 0.0, 0.0
        for i in range(alive.shape[1]):
            if alive[k, i]:
                cx += share * pos[k, i, 0]
                cy += share * pos[k, i, 1]
                cz += share * pos[k, i, 2]
        c_sum, d_sum = 0.0, 0.0
        part = 1.0 / alive.shape[1] if scoring.over_all else share  # a vehicle's part of a mean
        for i in range(alive.shape[1]):
            if alive[k, i]:
                x, y, z = pos[k, i, 0], pos[k, i, 1], pos[k, i, 2]
                g = min(reached[k, i], last)
                c_sum += part * math.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2)
                tx, ty, tz = targets[g, 0], targets[g, 1], targets[g, 2]
                d_sum += part * math.sqrt((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
        tally.center[k] += scoring.weight * c_sum
        tally.target[k] += scoring.weight * d_sum
