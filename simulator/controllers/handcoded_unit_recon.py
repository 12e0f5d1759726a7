"""handcoded-unit on a recon mission (docs/model.md §8): its target urge points to the
nearest cell the swarm has not seen (getNearestUnseen), the rest as handcoded-unit."""

from types import SimpleNamespace

import numpy as np

from simulator.controllers import handcoded_unit

SEXPR = ""  # not a GP program
TERMINALS = tuple(
    "getNearestUnseen" if t == "getTargetPosition" else t for t in handcoded_unit.TERMINALS
)


def control(s: SimpleNamespace) -> np.ndarray:
    return handcoded_unit.steer(s, s.getNearestUnseen)
