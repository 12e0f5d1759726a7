"""The state of K trials of n vehicles as arrays, and each trial's seeded start (SPEC §4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.geometry import closest_static
from simulator.maps import WorldMap

MAX_PLACEMENT_ROUNDS = 10_000


@dataclass
class SwarmState:
    pos: np.ndarray  # (K, n, 3) positions: the midpoint of each cone's axis
    vel: np.ndarray  # (K, n, 3)
    alive: np.ndarray  # (K, n) bool
    reached: np.ndarray  # (K, n) number of targets reached so far
    n_targets: int

    def current_target(self) -> np.ndarray:
        """Index of each vehicle's current target; after the last it stays the last."""
        return np.minimum(self.reached, self.n_targets - 1)


def start_state(rngs: list[np.random.Generator], world: WorldMap, config: SimConfig) -> SwarmState:
    starts = [start_one(rng, world, config) for rng in rngs]
    pos = np.stack([p for p, _ in starts])
    vel = np.stack([v for _, v in starts])
    k, n = pos.shape[:2]
    return SwarmState(pos, vel, np.ones((k, n), bool), np.zeros((k, n), int), len(world.targets))


def start_one(
    rng: np.random.Generator, world: WorldMap, config: SimConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Positions uniform in the start cube, a vehicle redrawn while it touches an earlier
    one or a solid; headings uniform on the sphere; speed = minimum speed."""
    n, half = config.vehicles, config.start_side / 2
    pos = world.start + rng.uniform(-half, half, (n, 3))
    for _ in range(MAX_PLACEMENT_ROUNDS):
        bad = _touching(pos, world, config)
        if not bad.any():
            break
        pos[bad] = world.start + rng.uniform(-half, half, (int(bad.sum()), 3))
    else:
        raise SimulationError(
            f"start: expected room for {n} vehicles without contact in a start cube of side "
            f"{config.start_side}; none found in {MAX_PLACEMENT_ROUNDS} rounds (raise start_side)"
        )
    heading = rng.normal(size=(n, 3))
    heading /= np.linalg.norm(heading, axis=1, keepdims=True)
    return pos, heading * config.min_speed


def _touching(pos: np.ndarray, world: WorldMap, config: SimConfig) -> np.ndarray:
    contact = 2 * config.contact_radius
    d2 = ((pos[:, None, :] - pos[None, :, :]) ** 2).sum(axis=2)
    earlier = np.tril(d2 <= contact * contact, k=-1)  # [i, j] with j < i
    _, dist = closest_static(pos, world)
    return earlier.any(axis=1) | (dist <= config.contact_radius)
