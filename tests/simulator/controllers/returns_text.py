import numpy as np

TERMINALS = ("myCurVelocity",)


def control(s):
    return np.full(s.myCurVelocity.shape, "fast")
