"""Compiled docs/model.md §4's guard mission for a whole batch: interceptions, strikes, each
team's tally and the end of a trial, at a step's end (after contact).

Team 0 (raiders) and team 1 (guards) are the swarm's two roles (simulator.teams). In order:

1. a live raider whose centre is within ``capture_radius`` (≤) of a live guard's is
   intercepted: it leaves the world (not a crash), the guard flies on;
2. a live raider whose centre is within ``target_radius`` (≤) of a target strikes it: it
   leaves the world, counted as a strike;
3. each team's C and D add what the live vehicles of that team give (kernels.mission's
   rule, applied to the team alone);
4. a trial with no raider left flying ends: its guards are retired (neither crashed nor
   tallied any more) and the trial is done at this step's end.

reference/guard.py is the same in numpy.
"""

from __future__ import annotations

import math

from numba import njit

from simulator.inputs import Scoring, State, Tally
from simulator.kernels.spread import spread_sums
from simulator.teams import Teams

STRUCK, INTERCEPTED = 1, 2  # Tally.fate


@njit(cache=True, inline="always")
def start_goals(state: State, teams: Teams) -> None:
    """Every vehicle's current target: its own goal, the same in every trial."""
    for k in range(state.reached.shape[0]):
        for i in range(state.reached.shape[1]):
            state.reached[k, i] = teams.goal[i]


@njit(cache=True, inline="always")
def guard_step(state: State, scoring: Scoring, tally: Tally, time: float) -> None:
    """The guard mission's part of the step ending at ``time`` (the module's 1–4)."""
    teams = scoring.teams
    _intercept(state, teams, tally, time)
    _strike(state, scoring, tally, time)
    for team in range(2):
        _accumulate_team(state, scoring, tally, team)
    _end_trials(state, teams, tally, time)


@njit(cache=True, inline="always")
def _intercept(state: State, teams: Teams, tally: Tally, time: float) -> None:
    pos, alive, team = state.pos, state.alive, teams.team
    r2 = teams.capture_radius * teams.capture_radius
    for k in range(alive.shape[0]):
        for i in range(alive.shape[1]):
            if team[i] != 0 or not alive[k, i]:
                continue
            for j in range(alive.shape[1]):
                if team[j] != 1 or not alive[k, j]:
                    continue
                d2 = (pos[k, i, 0] - pos[k, j, 0]) ** 2 + (pos[k, i, 1] - pos[k, j, 1]) ** 2
                d2 += (pos[k, i, 2] - pos[k, j, 2]) ** 2
                if d2 <= r2:
                    _leave(state, tally, k, i, INTERCEPTED, time)
                    break


@njit(cache=True, inline="always")
def _strike(state: State, scoring: Scoring, tally: Tally, time: float) -> None:
    pos, alive, team, points = state.pos, state.alive, scoring.teams.team, scoring.targets.point
    r2 = scoring.target_radius * scoring.target_radius
    for k in range(alive.shape[0]):
        for i in range(alive.shape[1]):
            if team[i] != 0 or not alive[k, i]:
                continue
            for g in range(points.shape[0]):
                d2 = (pos[k, i, 0] - points[g, 0]) ** 2 + (pos[k, i, 1] - points[g, 1]) ** 2
                d2 += (pos[k, i, 2] - points[g, 2]) ** 2
                if d2 <= r2:
                    _leave(state, tally, k, i, STRUCK, time)
                    break


@njit(cache=True, inline="always")
def _leave(state: State, tally: Tally, k: int, i: int, fate: int, time: float) -> None:
    state.alive[k, i] = False
    tally.fate[k, i], tally.fate_time[k, i] = fate, time


@njit(cache=True, inline="always")
def _accumulate_team(state: State, scoring: Scoring, tally: Tally, team: int) -> None:
    """The team's C adds w · mean over its live i of ‖p_i − its centre‖, its D w · mean
    ‖p_i − aim_i‖ (tally_over "all": over all of the team's vehicles, the gone adding 0)."""
    which = scoring.teams.team
    size = 0
    for i in range(which.shape[0]):
        size += which[i] == team
    for k in range(state.alive.shape[0]):
        count, c_sum, d_sum = spread_sums(
            state.pos, state.alive, state.aim, k, which, team, size, scoring.over_all, True
        )
        if count == 0:
            continue
        tally.team_center[k, team] += scoring.weight * c_sum
        tally.team_target[k, team] += scoring.weight * d_sum


@njit(cache=True, inline="always")
def _end_trials(state: State, teams: Teams, tally: Tally, time: float) -> None:
    alive, team = state.alive, teams.team
    for k in range(alive.shape[0]):
        if not math.isnan(tally.done[k]):
            continue
        raiding = False
        for i in range(alive.shape[1]):
            raiding = raiding or (alive[k, i] and team[i] == 0)
        if raiding:
            continue
        tally.done[k] = time
        for i in range(alive.shape[1]):
            alive[k, i] = False  # the guards retire: the trial is over
