"""Every desired velocity is NaN or zero: docs/model.md §5 step 2 keeps the current velocity."""

import numpy as np

TERMINALS = ("myCurVelocity",)


def control(s):
    out = np.full_like(s.myCurVelocity, np.nan)
    out[::2] = 0.0
    return out
