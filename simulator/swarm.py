"""Each trial's seeded start (docs/model.md §4): the swarm's state arrays before the first step."""

from __future__ import annotations

import numpy as np

from simulator import kernels
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.inputs import Inputs, State

MAX_PLACEMENT_ROUNDS = 1_000


def start_state(rngs: list[np.random.Generator], inputs: Inputs, config: SimConfig) -> State:
    starts = [start_one(rng, inputs, config) for rng in rngs]
    pos = np.stack([p for p, _ in starts])
    vel = np.stack([v for _, v in starts])
    k, n = pos.shape[:2]
    cells = inputs.scoring.recon.cells
    aim, seen = np.zeros((k, n, 3)), np.zeros((k, cells), bool)
    state = State(pos, vel, np.ones((k, n), bool), np.zeros((k, n), np.int64), aim, seen)
    kernels.start_aims(state, inputs.scoring)
    return state


def start_one(
    rng: np.random.Generator, inputs: Inputs, config: SimConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Positions uniform in the start cube (on a guard mission, each team's own) and
    headings uniform on the sphere, at minimum speed; a vehicle whose cone touches a solid
    or a lower vehicle's cone is drawn again."""
    n, half = config.vehicles, config.start_side / 2
    teams = inputs.scoring.teams.starts  # a guard mission's: each team its own cube
    start = teams if len(teams) else inputs.start
    pos = start + rng.uniform(-half, half, (n, 3))
    heading = _headings(rng, n)
    for _ in range(MAX_PLACEMENT_ROUNDS):
        bad = _touching(pos, heading, inputs, config.uses_grid)
        if not bad.any():
            return pos, heading * config.min_speed
        count = int(bad.sum())
        pos[bad] = (start[bad] if len(teams) else start) + rng.uniform(-half, half, (count, 3))
        heading[bad] = _headings(rng, count)
    raise SimulationError(
        f"start: expected room for {n} vehicles without contact in a start cube of side "
        f"{config.start_side}; none found in {MAX_PLACEMENT_ROUNDS} rounds (raise start_side)"
    )


def _headings(rng: np.random.Generator, count: int) -> np.ndarray:
    heading = rng.normal(size=(count, 3))
    return heading / np.linalg.norm(heading, axis=1, keepdims=True)


def _touching(pos: np.ndarray, heading: np.ndarray, inputs: Inputs, grid: bool) -> np.ndarray:
    alive = np.ones((1, len(pos)), bool)
    first, second = kernels.find_pairs(pos[None], alive, 2 * inputs.body.bound, grid)
    return kernels.touching_rows(pos, heading, inputs.body, inputs.solids, first, second)
