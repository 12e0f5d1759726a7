"""The hand-coded controller with unit urges (docs/model.md §8, ``handcoded-unit``).

The thesis's equation 27 weighs four urges, a = 5·v_avoid + 1·v_center + 3·v_target +
2·v_noise, "determined experimentally to minimize crashing"; that only makes sense for
urges of comparable size. Breve's own swarm demonstration, whose bird is the thesis's cone
and whose noise is the thesis's, scales every urge to unit length before weighting: so
does this reading (a zero urge stays zero). As a controller it returns v0 + a / 2, so that
the simulator's constraint a = 2 (v1 − v0) applies exactly a (before the caps).
"""

from types import SimpleNamespace

import numpy as np

from primitives.vector import normalize

SEXPR = ""  # not a GP program
TERMINALS = ("myCurVelocity", "getTargetPosition", "avoidVector", "centerVector", "noise")


def control(s: SimpleNamespace) -> np.ndarray:
    return steer(s, s.getTargetPosition)


def steer(s: SimpleNamespace, goal: np.ndarray) -> np.ndarray:
    """The unit urges with ``goal`` for v_target (handcoded_unit_recon: the nearest unseen
    cell)."""
    accel = 5.0 * normalize(s.avoidVector) + 1.0 * normalize(s.centerVector)
    accel = accel + 3.0 * normalize(goal) + 2.0 * normalize(s.noise)
    return s.myCurVelocity + accel / 2.0
