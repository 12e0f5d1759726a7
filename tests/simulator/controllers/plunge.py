"""Straight down as hard as the limits allow: with a large acceleration cap and turn limit
every vehicle points down after one step."""

import numpy as np

TERMINALS = ("myCurVelocity",)


def control(s):
    return s.myCurVelocity * 0 + np.array([0.0, -1e6, 0.0])
