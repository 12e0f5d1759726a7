"""What a controller sees: its module's TERMINALS, computed for every vehicle of the batch.

Beside the GP terminals (SPEC §2) a controller module may ask for three senses the
simulator provides (the hand-coded controllers of SPEC §7 need them):

- ``noise``: uniform in [−1, 1]³, fresh each step, from each trial's own generator;
- ``avoidVector``: mean (own − other) over neighbours closer than d_min (default 1.5);
- ``centerVector``: mean (other − own) over neighbours farther than d_comfort (default 3.0).

The neighbour senses, the nearest obstacle and the target come from one call of the sense
kernel; the rest are the state's own arrays or constants.
"""

from __future__ import annotations

from types import ModuleType, SimpleNamespace

import numpy as np

from primitives import CONSTANTS, TERMINALS
from simulator import kernels
from simulator.inputs import Inputs, State

EXTRA_SENSES = ("noise", "avoidVector", "centerVector")
KNOWN_SENSES = (*TERMINALS, *EXTRA_SENSES)
_KERNEL_ROW = {name: row for row, name in enumerate(kernels.SENSE_ROWS)}


class Senses:
    """Builds the controller's ``s`` each step: one attribute per name, each (rows, 3)."""

    def __init__(
        self,
        names: tuple[str, ...],
        rows: int,
        engine: ModuleType,
        state: State,
        inputs: Inputs,
        pairs: tuple,
    ) -> None:
        """``state``, ``inputs`` and ``pairs``: examples of the types every step will pass."""
        self.names = names
        self.constants = {
            name: np.broadcast_to(np.array(CONSTANTS[name], float), (rows, 3))  # read-only
            for name in names
            if name in CONSTANTS
        }
        self.from_kernel = [name for name in names if name in _KERNEL_ROW]
        self.wants = np.array([name in self.from_kernel for name in kernels.SENSE_ROWS])
        self.table = np.zeros((len(kernels.SENSE_ROWS), rows, 3))
        self.sense_all = engine.bind(
            engine.sense_all, state, inputs.scoring, inputs.sensing, inputs.solids, self.wants,
            *pairs, self.table,
        )  # fmt: skip

    def namespace(
        self, state: State, inputs: Inputs, pairs: tuple, rngs: list[np.random.Generator]
    ) -> SimpleNamespace:
        values = dict(self.constants)
        if self.from_kernel:
            table = np.zeros_like(self.table)  # the controller may keep what it was given
            self.sense_all(
                state, inputs.scoring, inputs.sensing, inputs.solids, self.wants, *pairs, table
            )
            values.update({name: table[_KERNEL_ROW[name]] for name in self.from_kernel})
        for name in self.names:
            if name not in values:
                values[name] = _direct(name, state, rngs)
        return SimpleNamespace(**values)


def _direct(name: str, state: State, rngs: list[np.random.Generator]) -> np.ndarray:
    if name == "myCurVelocity":
        return state.vel.reshape(-1, 3).copy()
    if name == "myCurPosition":
        return state.pos.reshape(-1, 3).copy()
    n = state.pos.shape[1]  # noise
    return np.concatenate([rng.uniform(-1.0, 1.0, (n, 3)) for rng in rngs])
