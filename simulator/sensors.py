"""The sensor values of SPEC §2 for every vehicle of every trial, computed only on demand.

Beside the GP terminals a controller module may ask, in its TERMINALS, for these
simulator-provided senses (the hand-coded controller of SPEC §7 needs them):

- ``noise``: uniform in [−1, 1]³, fresh each step, from the trial's own generator;
- ``avoidVector``: mean (own − other) over neighbours closer than d_min (default 1.5);
- ``centerVector``: mean (other − own) over neighbours farther than d_comfort (default 3.0).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from primitives import CONSTANTS, TERMINALS
from simulator.config import SimConfig
from simulator.geometry import closest_static
from simulator.maps import WorldMap

EXTRA_SENSES = ("noise", "avoidVector", "centerVector")
KNOWN_SENSES = (*TERMINALS, *EXTRA_SENSES)
NEIGHBOUR_SENSES = frozenset(
    {"getAvgVelocity", "getCenterNeighbors", "myClosestNeighbor", "getAwayVector"}
    | {"getCloserVector", "getAvgHeading", "avoidVector", "centerVector"}
)


class Senses:
    """Computes the requested senses of one step; ``namespace()`` is the controller's ``s``."""

    def __init__(self, names: tuple[str, ...], world: WorldMap, config: SimConfig, rows: int):
        self.names, self.world, self.config = names, world, config
        self.constants = {}
        for name in names:
            if name in CONSTANTS:
                value = np.broadcast_to(np.array(CONSTANTS[name]), (rows, 3))
                self.constants[name] = value  # a read-only view: nobody can change it
        self.wants_neighbours = bool(NEIGHBOUR_SENSES & set(names))

    def namespace(self, state, nb, rngs: list[np.random.Generator]) -> SimpleNamespace:
        values = {name: self.value(name, state, nb, rngs) for name in self.names}
        return SimpleNamespace(**values)

    def value(self, name, state, nb, rngs) -> np.ndarray:
        """One sense for every vehicle, (K·n, 3); ``nb`` is needed for neighbour senses."""
        if name in self.constants:
            return self.constants[name]
        value = getattr(self, "_" + name)(state, nb, rngs)
        return value.reshape(-1, 3)

    def _myCurVelocity(self, state, nb, rngs):
        return state.vel.copy()

    def _myCurPosition(self, state, nb, rngs):
        return state.pos.copy()

    def _getTargetPosition(self, state, nb, rngs):
        return self.world.targets[state.current_target()] - state.pos

    def _getClosestObstacle(self, state, nb, rngs):
        flat = state.pos.reshape(-1, 3)
        point, dist = closest_static(flat, self.world)
        return np.where((dist <= self.config.sensor_radius)[:, None], point - flat, 0.0)

    def _getAvgVelocity(self, state, nb, rngs):
        mean, _ = nb.mean_of(state.vel)
        return mean  # an empty set's mean is already zero

    def _getAvgHeading(self, state, nb, rngs):
        speed = np.sqrt(np.einsum("knc,knc->kn", state.vel, state.vel))[..., None]
        mean, _ = nb.mean_of(state.vel / speed)
        return mean

    def _getCenterNeighbors(self, state, nb, rngs):
        return _towards(nb, state.pos, None)

    def _myClosestNeighbor(self, state, nb, rngs):
        return nb.closest_offset()

    def _getAwayVector(self, state, nb, rngs):
        return -_towards(nb, state.pos, nb.closer_than(self.config.r_crowded))

    def _getCloserVector(self, state, nb, rngs):
        return _towards(nb, state.pos, nb.farther_than(self.config.r_isolated))

    def _avoidVector(self, state, nb, rngs):
        return -_towards(nb, state.pos, nb.closer_than(self.config.d_min))

    def _centerVector(self, state, nb, rngs):
        return _towards(nb, state.pos, nb.farther_than(self.config.d_comfort))

    def _noise(self, state, nb, rngs):
        n = state.pos.shape[1]
        return np.stack([rng.uniform(-1.0, 1.0, (n, 3)) for rng in rngs])


def _towards(nb, pos: np.ndarray, mask) -> np.ndarray:
    """Mean of (other − own) over the set, zero where the set is empty."""
    mean, some = nb.mean_of(pos, mask)
    return np.where(some[..., None], mean - pos, 0.0)
