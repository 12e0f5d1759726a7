"""The guard mission of reference, in numpy (kernels/guard.py's oracle): interceptions from
a dense raider × guard table, strikes from a raider × target table, each team's tally and
the end of a trial."""

from __future__ import annotations

import numpy as np

from simulator.inputs import Scoring, State, Tally
from simulator.kernels.guard import INTERCEPTED, STRUCK


def guard_step(state: State, scoring: Scoring, tally: Tally, time: float) -> None:
    teams = scoring.teams
    raider, guard = teams.team == 0, teams.team == 1
    gap = state.pos[:, :, None] - state.pos[:, None, :]  # [k, i, j] = p_i − p_j
    near = np.einsum("kijc,kijc->kij", gap, gap) <= teams.capture_radius**2
    guards_live = state.alive & guard[None]
    caught = (near & guards_live[:, None, :]).any(axis=2) & state.alive & raider[None]
    _leave(state, tally, caught, INTERCEPTED, time)
    to_target = state.pos[:, :, None] - scoring.targets.point[None, None]  # [k, i, g]
    inside = np.einsum("kigc,kigc->kig", to_target, to_target) <= scoring.target_radius**2
    struck = inside.any(axis=2) & state.alive & raider[None]
    _leave(state, tally, struck, STRUCK, time)
    for team in range(2):
        _accumulate_team(state, scoring, tally, teams.team == team, team)
    over = np.isnan(tally.done) & ~(state.alive & raider[None]).any(axis=1)
    tally.done[over] = time
    state.alive[over] = False  # the guards retire


def _leave(state: State, tally: Tally, who: np.ndarray, fate: int, time: float) -> None:
    state.alive[who] = False
    tally.fate[who], tally.fate_time[who] = fate, time


def _accumulate_team(
    state: State, scoring: Scoring, tally: Tally, member: np.ndarray, team: int
) -> None:
    live = state.alive & member[None]
    count = live.sum(axis=1)
    share = live / np.maximum(count, 1)[:, None]
    centre = np.einsum("kn,knc->kc", share, state.pos)
    if scoring.over_all:
        share = live / member.sum()
    c = np.linalg.norm(state.pos - centre[:, None], axis=2)
    d = np.linalg.norm(state.pos - state.aim, axis=2)
    tally.team_center[:, team] += scoring.weight * np.einsum("kn,kn->k", share, c)
    tally.team_target[:, team] += scoring.weight * np.einsum("kn,kn->k", share, d)
