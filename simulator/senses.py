"""What a controller sees: its module's TERMINALS, for every vehicle of the batch.

Beside the GP terminals (docs/model.md §2) a controller module may ask for three senses the
simulator provides (the hand-coded controllers need them; docs/model.md §8):

- ``noise``: uniform in [−1, 1]³, fresh each step, from each trial's own generator;
- ``avoidVector``: mean (own − other) over neighbours closer than d_min (default 1.5);
- ``centerVector``: mean (other − own) over neighbours farther than d_comfort (default 3.0).

The neighbour senses, the nearest obstacle and the target come from the sense kernel's
table (kernels.SENSE_ROWS); the rest are the state's own arrays or constants.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from primitives import CONSTANTS, TERMINALS
from simulator.inputs import Noise, State
from simulator.kernels import SENSE_ROWS
from simulator.kernels.noise import POSITION, SENSE_CHANNELS, VELOCITY, perturb

EXTRA_SENSES = ("noise", "avoidVector", "centerVector")
KNOWN_SENSES = (*TERMINALS, *EXTRA_SENSES)
_KERNEL_ROW = {name: row for row, name in enumerate(SENSE_ROWS)}


class Senses:
    """Builds the controller's ``s`` each step: one attribute per name, each (rows, 3)."""

    def __init__(self, names: tuple[str, ...], rows: int) -> None:
        self.names, self.rows = names, rows
        self.constants = {
            name: np.broadcast_to(np.array(CONSTANTS[name], float), (rows, 3))  # read-only
            for name in names
            if name in CONSTANTS
        }
        self.from_kernel = [(name, _KERNEL_ROW[name]) for name in names if name in _KERNEL_ROW]
        self.wants = np.array([name in names for name in SENSE_ROWS])  # the kernel's rows
        self.direct = [n for n in names if n not in self.constants and n not in _KERNEL_ROW]
        sensed = {name: SENSE_CHANNELS[row] for name, row in _KERNEL_ROW.items()}
        channels = {**sensed, "myCurVelocity": VELOCITY, "myCurPosition": POSITION}
        self.noisy = [(n, channels[n]) for n in names if n in channels]

    def table(self) -> np.ndarray:
        """A zeroed table for the sense kernel to fill (a new one each step: the controller
        may keep what it was given)."""
        return np.zeros((len(SENSE_ROWS), self.rows, 3))

    def namespace(
        self,
        state: State,
        table: np.ndarray,
        rngs: list[np.random.Generator],
        noise: Noise | None = None,
        tick: int = 0,
    ) -> SimpleNamespace:
        """The controller's ``s`` for the step ending at tick × dt; with sensor noise every
        sensed value is perturbed (not the constants, not ``noise``) as kernels.flight
        perturbs them for a PROGRAM."""
        values = dict(self.constants)
        for name, row in self.from_kernel:
            values[name] = table[row]
        for name in self.direct:
            values[name] = _direct(name, state, rngs)
        if noise is not None and noise.sensor > 0:
            n = state.alive.shape[1]
            for name, channel in self.noisy:
                perturb(values[name], noise.keys, n, tick, channel, noise.sensor, noise.relative)
        return SimpleNamespace(**values)


def _direct(name: str, state: State, rngs: list[np.random.Generator]) -> np.ndarray:
    if name == "myCurVelocity":
        return state.vel.reshape(-1, 3).copy()
    if name == "myCurPosition":
        return state.pos.reshape(-1, 3).copy()
    n = state.pos.shape[1]  # noise
    return np.concatenate([rng.uniform(-1.0, 1.0, (n, 3)) for rng in rngs])
