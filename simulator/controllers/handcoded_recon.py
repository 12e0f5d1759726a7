"""handcoded on a recon mission (docs/model.md §8): its target urge points to the
nearest cell the swarm has not seen (getNearestUnseen), the rest as handcoded."""

from types import SimpleNamespace

import numpy as np

from simulator.controllers import handcoded

SEXPR = ""  # not a GP program
TERMINALS = tuple(
    "getNearestUnseen" if t == "getTargetPosition" else t for t in handcoded.TERMINALS
)


def control(s: SimpleNamespace) -> np.ndarray:
    return handcoded.steer(s, s.getNearestUnseen)
