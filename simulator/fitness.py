"""The objectives of docs/model.md §7 for each trial, from the tally the step kernel accumulates.

C = Σ steps w · mean‖p_i − centre‖, D = Σ steps w · mean‖p_i − target_i‖ (w = dt / 0.05),
CP = β · L · Σ crashed (T − t_crash) / 0.05, R = (vehicle, target) pairs reached, and
F = (C + D + CP) · (n·|G| − R) / (n·|G| + 1) (equations 25–26, ``fitness = "eq25"``), or
the initial tests' equation 31 (``"eq31"``): F = (C + D) · (n·|G| − R) / (n·|G| + 1) ·
(crashes + 1), a crash counted whenever it happens. The crash penalty CP is reported under
both.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from simulator.config import SimConfig
from simulator.inputs import BREVE_STEP, State, Tally  # crash_cause 1, 2, 3: inputs.CAUSES
from simulator.maps import WorldMap


@dataclass(frozen=True)
class TrialResult:
    seed: int
    fitness: float
    targets_reached: int
    crashes: int
    center_dist: float
    target_dist: float
    crash_penalty: float
    crashes_ground: int
    crashes_obstacle: int
    crashes_vehicle: int
    mean_crash_time: float | None  # None: no vehicle crashed

    def to_dict(self) -> dict:
        return asdict(self)


def fitness_value(
    c: float,
    d: float,
    cp: float,
    reached: int,
    n: int,
    n_targets: int,
    crashes: int = 0,
    rule: str = "eq25",
) -> float:
    """F of one trial by ``rule`` (SimConfig.fitness): equation 25 or equation 31."""
    pairs = n * n_targets
    if rule == "eq31":
        return (c + d) * (pairs - reached) / (pairs + 1) * (crashes + 1)
    return (c + d + cp) * (pairs - reached) / (pairs + 1)


def new_tally(shape: tuple[int, int]) -> Tally:
    return Tally(
        np.zeros(shape[0]), np.zeros(shape[0]), np.full(shape, np.nan), np.zeros(shape, np.int64)
    )


def results(
    tally: Tally, state: State, seeds: list[int], world: WorldMap, config: SimConfig, end: float
) -> list[TrialResult]:
    n, n_targets = state.alive.shape[1], len(world.targets)
    lost = np.nan_to_num(end - tally.crash_time, nan=0.0).sum(axis=1) / BREVE_STEP
    penalty = config.beta * world.path_length * lost
    return [
        _trial(k, seed, tally, state, penalty[k], n, n_targets, config.fitness)
        for k, seed in enumerate(seeds)
    ]


def _trial(
    k: int,
    seed: int,
    tally: Tally,
    state: State,
    penalty: float,
    n: int,
    n_targets: int,
    rule: str,
) -> TrialResult:
    reached = int(state.reached[k].sum())
    c, d, cp = float(tally.center[k]), float(tally.target[k]), float(penalty)
    times = tally.crash_time[k][np.isfinite(tally.crash_time[k])]
    ground, obstacle, vehicle = (int((tally.crash_cause[k] == 1 + i).sum()) for i in range(3))
    return TrialResult(
        seed=seed,
        fitness=fitness_value(c, d, cp, reached, n, n_targets, len(times), rule),
        targets_reached=reached,
        crashes=len(times),
        center_dist=c,
        target_dist=d,
        crash_penalty=cp,
        crashes_ground=ground,
        crashes_obstacle=obstacle,
        crashes_vehicle=vehicle,
        mean_crash_time=float(times.mean()) if len(times) else None,
    )
