"""Hand-coded teams for a guard mission (docs/model.md §8, ``handcoded-guard``): a fixed
opponent for either team's evolved programs.

- Role 0, the raiders, fly straight for their target, avoiding only each other: a = 5 ·
  unit(v_avoid) + 3 · unit(v_target) (handcoded-unit's urges without centring or noise).
- Role 1, the guards, turn toward the nearest raider they sense (getClosestEnemy) and,
  while they sense none, orbit their target at ORBIT in the horizontal plane: a tangent
  urge plus a radial one toward the orbit, as large as the miss over ORBIT (at most 1).

As handcoded-unit, it returns v0 + a / 2, so that step 3's 2 (v1 − v0) is exactly a.
"""

from types import SimpleNamespace

import numpy as np

from primitives.vector import normalize

SEXPR = ""  # not a GP program
ROLES = 2
TERMINALS = ("myCurVelocity", "getTargetPosition", "getClosestEnemy", "avoidVector")
ORBIT = 5.0  # the guards' orbit about their target: beyond the target radius 2.5
UP = np.array([0.0, 1.0, 0.0])


def control(s: SimpleNamespace, role: int) -> np.ndarray:
    goal = s.getTargetPosition if role == 0 else guard_goal(s)
    accel = 5.0 * normalize(s.avoidVector) + 3.0 * normalize(goal)
    return s.myCurVelocity + accel / 2.0


def guard_goal(s: SimpleNamespace) -> np.ndarray:
    """Toward the nearest raider sensed, else along the orbit about the target."""
    to_target = s.getTargetPosition
    dist = np.linalg.norm(to_target, axis=1, keepdims=True)
    miss = np.clip((dist - ORBIT) / ORBIT, -1.0, 1.0)
    orbit = normalize(np.cross(to_target, UP)) + miss * normalize(to_target)
    sensed = np.linalg.norm(s.getClosestEnemy, axis=1, keepdims=True) > 0
    return np.where(sensed, s.getClosestEnemy, orbit)
