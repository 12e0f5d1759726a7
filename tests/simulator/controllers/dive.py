"""Straight down, hard: every vehicle reaches the ground."""

import numpy as np

TERMINALS = ("myCurVelocity",)


def control(s):
    return s.myCurVelocity * 0 + np.array([0.0, -100.0, 0.0])
