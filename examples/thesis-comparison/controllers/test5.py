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

from primitives.vector import vAdd, vDiv, vSub

SEXPR = '(vAdd (vDiv unitVector getCenterNeighbors) (vSub getTargetPosition myClosestNeighbor))'
TERMINALS = ('unitVector', 'getCenterNeighbors', 'getTargetPosition', 'myClosestNeighbor')
PROGRAM = (
    ('vDiv', 0, 'unitVector', 'getCenterNeighbors'),
    ('vSub', 1, 'getTargetPosition', 'myClosestNeighbor'),
    ('vAdd', 0, 0, 1),
)
RESULT = 0


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's (docs/model.md §5)
        tVar0 = vDiv(s.unitVector, s.getCenterNeighbors)
        tVar1 = vSub(s.getTargetPosition, s.myClosestNeighbor)
        tVar0 = vAdd(tVar0, tVar1)
        return tVar0
