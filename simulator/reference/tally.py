"""Targets and objectives of reference, in numpy (kernels/tally.py's oracle)."""

from __future__ import annotations

import numpy as np

from simulator.inputs import Scoring, State, Tally


def reach_targets(state: State, scoring: Scoring) -> None:
    n_targets = len(scoring.targets)
    aim = scoring.targets[np.minimum(state.reached, n_targets - 1)]
    gap = state.pos - aim
    inside = np.einsum("knc,knc->kn", gap, gap) <= scoring.target_radius**2
    state.reached[...] += inside & state.alive & (state.reached < n_targets)


def accumulate(state: State, scoring: Scoring, tally: Tally) -> None:
    alive = state.alive
    count = alive.sum(axis=1)
    share = alive / np.maximum(count, 1)[:, None]  # mean weights, 0 for the dead
    centre = np.einsum("kn,knc->kc", share, state.pos)
    if scoring.over_all:  # every vehicle counts, a crashed one adding 0
        share = alive / alive.shape[1]
    tally.center[...] += scoring.weight * np.einsum(
        "kn,kn->k", share, _norm(state.pos - centre[:, None])
    )
    aim = scoring.targets[np.minimum(state.reached, len(scoring.targets) - 1)]
    tally.target[...] += scoring.weight * np.einsum("kn,kn->k", share, _norm(state.pos - aim))


def _norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("knc,knc->kn", a, a))
