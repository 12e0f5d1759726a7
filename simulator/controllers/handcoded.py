"""The thesis's hand-coded comparison controller (its equation 27, docs/model.md §8).

It commands the acceleration a = 5·v_avoid + 1·v_center + 3·v_target + 2·v_noise and, as a
controller, returns the desired velocity v0 + a / 2, so that the simulator's constraint
a = 2 (v1 − v0) applies exactly a (before the caps). ``avoidVector``, ``centerVector`` and
``noise`` are senses the simulator provides beside the GP terminals (simulator.sensors).
"""

from types import SimpleNamespace

import numpy as np

SEXPR = ""  # not a GP program
TERMINALS = ("myCurVelocity", "getTargetPosition", "avoidVector", "centerVector", "noise")


def control(s: SimpleNamespace) -> np.ndarray:
    return steer(s, s.getTargetPosition)


def steer(s: SimpleNamespace, goal: np.ndarray) -> np.ndarray:
    """Equation 27 with ``goal`` for v_target (handcoded_recon: the nearest unseen cell)."""
    accel = 5.0 * s.avoidVector + 1.0 * s.centerVector + 3.0 * goal
    accel = accel + 2.0 * s.noise
    return s.myCurVelocity + accel / 2.0
