"""Missions of reference, in numpy (kernels/mission.py's oracle): where the targets are, the
events, the targets reached, the recon cells seen from a dense vehicle × cell table, the
tally and when the mission is done."""

from __future__ import annotations

import math

import numpy as np

from simulator.inputs import MISSIONS, Recon, Scoring, State, Tally, Targets
from simulator.reference.guard import guard_step

RECON, GUARD = MISSIONS.index("recon"), MISSIONS.index("guard")


def target_points(targets: Targets, t: float) -> np.ndarray:
    """Every target's position at t (G, 3)."""
    out = targets.point.copy()
    angle = 2 * math.pi * t / np.where(targets.period > 0, targets.period, 1.0)
    r = targets.radius
    circle, eight = targets.shape == 2, targets.shape == 3
    out[circle, 0] += r[circle] * np.cos(angle[circle])
    out[circle, 2] += r[circle] * np.sin(angle[circle])
    s = np.sin(angle)
    out[eight, 0] += r[eight] * s[eight]
    out[eight, 2] += r[eight] * s[eight] * np.cos(angle[eight])
    for g in np.flatnonzero(targets.shape == 1):
        out[g] = _along_path(targets, int(g), t)
    return out


def _along_path(targets: Targets, g: int, t: float) -> np.ndarray:
    rows = slice(targets.path_first[g], targets.path_first[g] + targets.path_rows[g])
    w, along = targets.waypoints[rows], targets.along[rows]
    s = targets.speed[g] * t
    s = math.fmod(s, along[-1]) if targets.closed[g] else min(s, along[-1])
    ahead = np.flatnonzero((s <= along[1:]) & (np.diff(along) > 0))
    if len(ahead) == 0:
        return w[-1].copy()
    j = ahead[0]
    return w[j] + (s - along[j]) / (along[j + 1] - along[j]) * (w[j + 1] - w[j])


def phase_of(targets: Targets, tick: int) -> int:
    return int(np.flatnonzero(targets.phase_tick <= tick)[-1])


def mission_step(state: State, scoring: Scoring, tally: Tally, tick: int, time: float) -> None:
    if scoring.mission == GUARD:
        guard_step(state, scoring, tally, time)
        return
    if scoring.mission == RECON:
        _see_cells(state, scoring.recon, tally)
        accumulate(state, scoring, tally)
        share = tally.seen_count / scoring.recon.cells
        tally.coverage[:, tick - 1] = share
        tally.done[np.isnan(tally.done) & (tally.seen_count == scoring.recon.cells)] = time
        return
    targets = scoring.targets
    phase = phase_of(targets, tick)
    last = int(targets.phase_last[phase])
    points = target_points(targets, time)
    if phase > 0 and targets.phase_tick[phase] == tick:
        state.reached[...] = targets.phase_first[phase]
    state.aim[...] = points[np.minimum(state.reached, last)]
    gap = state.pos - state.aim
    inside = (np.einsum("knc,knc->kn", gap, gap) <= scoring.target_radius**2) & state.alive
    targets_only = scoring.mission == MISSIONS.index("targets")
    counted = inside & (state.reached <= last) if targets_only else inside
    tally.within[...] += counted  # (reported on tracking only: on targets, until the last)
    if not targets_only:  # tracking's A: each live vehicle off its target
        tally.mission[...] += scoring.weight * scoring.worth * (state.alive & ~inside).sum(axis=1)
    moving_on = inside & (state.reached <= last)
    state.reached[...] += moving_on
    tally.hits[...] += moving_on
    state.aim[...] = points[np.minimum(state.reached, last)]
    accumulate(state, scoring, tally)
    if phase == len(targets.phase_tick) - 1:
        past = (~state.alive | (state.reached > last)).all(axis=1) & state.alive.any(axis=1)
        tally.done[np.isnan(tally.done) & past] = time


def accumulate(state: State, scoring: Scoring, tally: Tally) -> None:
    alive = state.alive
    count = alive.sum(axis=1)
    share = alive / np.maximum(count, 1)[:, None]  # mean weights, 0 for the dead
    centre = np.einsum("kn,knc->kc", share, state.pos)
    if scoring.over_all:  # every vehicle counts, a crashed one adding 0
        share = alive / alive.shape[1]
    some = count > 0
    tally.center[...] += scoring.weight * np.einsum(
        "kn,kn->k", share, _norm(state.pos - centre[:, None])
    )
    if scoring.mission == RECON:
        unseen = (scoring.recon.cells - tally.seen_count) / scoring.recon.cells
        price = scoring.weight * scoring.worth * alive.shape[1]  # n vehicle-equivalents
        tally.mission[some] += (price * unseen)[some]
        return
    tally.target[...] += scoring.weight * np.einsum("kn,kn->k", share, _norm(state.pos - state.aim))


def cell_centres(recon: Recon) -> np.ndarray:
    nx, ny, nz = recon.counts
    index = np.stack(
        np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), axis=-1
    ).reshape(-1, 3)
    return recon.low + (index + 0.5) * recon.side


def _see_cells(state: State, recon: Recon, tally: Tally) -> None:
    gap = cell_centres(recon)[None, None] - state.pos[:, :, None]  # [k, i, c]
    d2 = gap[..., 0] ** 2 + gap[..., 1] ** 2 + gap[..., 2] ** 2
    seen_now = ((d2 <= recon.view_radius**2) & state.alive[:, :, None]).any(axis=1)
    state.seen[...] |= seen_now
    tally.seen_count[...] = state.seen.sum(axis=1)


def nearest_unseen(state: State, recon: Recon) -> np.ndarray:
    """(K, n, 3): each vehicle's vector to the nearest unseen cell's centre, zero if none."""
    centres = cell_centres(recon)
    gap = centres[None, None] - state.pos[:, :, None]
    d2 = gap[..., 0] ** 2 + gap[..., 1] ** 2 + gap[..., 2] ** 2
    d2 = np.where(state.seen[:, None, :], np.inf, d2)
    if recon.cells == 0:
        return np.zeros(state.pos.shape)
    nearest = d2.argmin(axis=2)  # the lowest index among equals
    offset = np.take_along_axis(gap, nearest[..., None, None], axis=2)[:, :, 0]
    some = np.any(~state.seen, axis=1)[:, None, None]
    return np.where(some, offset, 0.0)


def _norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("knc,knc->kn", a, a))
