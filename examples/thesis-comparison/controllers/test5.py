"""A swarm controller written by `convert` (swarm-gp): regenerate it rather than edit it.

control(s) runs the program SEXPR for every vehicle at once. Each terminal named in
TERMINALS is an attribute of s holding an (n, 3) float array of sensor values, one row per
vehicle; the result is the (n, 3) array of desired velocities.

PROGRAM is the same program as data, one row per line of control(s): (function,
destination register, then the function's operands), an int operand a register tVarN, a
str a terminal; the result is register RESULT (or, an str, that terminal). The simulator
runs PROGRAM compiled; control(s) is its reference and gives the same bits.
"""

import numpy as np

from primitives.vector import vSub

SEXPR = '(vSub getTargetPosition myClosestNeighbor)'
TERMINALS = ('getTargetPosition', 'myClosestNeighbor')
PROGRAM = (
    ('vSub', 0, 'getTargetPosition', 'myClosestNeighbor'),
)
RESULT = 0


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's (docs/model.md §5)
        tVar0 = vSub(s.getTargetPosition, s.myClosestNeighbor)
        return tVar0
