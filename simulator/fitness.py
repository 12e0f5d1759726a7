"""The objectives of SPEC §6, accumulated step by step for the live vehicles of each trial.

C = Σ steps w · mean‖p_i − centre‖, D = Σ steps w · mean‖p_i − target_i‖ (w = dt / 0.05),
CP = β · L · Σ crashed (T − t_crash) / 0.05, R = (vehicle, target) pairs reached, and
F = (C + D + CP) · (n·|G| − R) / (n·|G| + 1).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from simulator.config import SimConfig
from simulator.maps import WorldMap

BREVE_STEP = 0.05  # the thesis's accumulation step: weights and penalties are per 0.05


@dataclass(frozen=True)
class TrialResult:
    seed: int
    fitness: float
    targets_reached: int
    crashes: int
    center_dist: float
    target_dist: float
    crash_penalty: float

    def to_dict(self) -> dict:
        return asdict(self)


def fitness_value(c: float, d: float, cp: float, reached: int, n: int, n_targets: int) -> float:
    pairs = n * n_targets
    return (c + d + cp) * (pairs - reached) / (pairs + 1)


class Tally:
    """Per-trial running sums over steps: C, D and each vehicle's crash time."""

    def __init__(self, shape: tuple[int, int], world: WorldMap, config: SimConfig, end: float):
        self.world, self.config, self.end = world, config, end
        self.weight = config.dt / BREVE_STEP
        self.center = np.zeros(shape[0])
        self.target = np.zeros(shape[0])
        self.crash_time = np.full(shape, np.nan)

    def crashed(self, newly: np.ndarray, time: float) -> None:
        self.crash_time[newly] = time

    def add_step(self, state) -> None:
        alive = state.alive
        count = alive.sum(axis=1)
        share = alive / np.maximum(count, 1)[:, None]  # mean weights, 0 for the dead
        centre = np.einsum("kn,knc->kc", share, state.pos)
        self.center += self.weight * np.einsum(
            "kn,kn->k", share, _norm(state.pos - centre[:, None])
        )
        aim = self.world.targets[state.current_target()]
        self.target += self.weight * np.einsum("kn,kn->k", share, _norm(state.pos - aim))

    def results(self, state, seeds: list[int]) -> list[TrialResult]:
        n, n_targets = state.alive.shape[1], state.n_targets
        lost = np.nan_to_num(self.end - self.crash_time, nan=0.0).sum(axis=1) / BREVE_STEP
        penalty = self.config.beta * self.world.path_length * lost
        out = []
        for k, seed in enumerate(seeds):
            reached = int(state.reached[k].sum())
            c, d, cp = float(self.center[k]), float(self.target[k]), float(penalty[k])
            f = fitness_value(c, d, cp, reached, n, n_targets)
            crashes = int(np.isfinite(self.crash_time[k]).sum())
            out.append(TrialResult(seed, f, reached, crashes, c, d, cp))
        return out


def _norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("knc,knc->kn", a, a))
