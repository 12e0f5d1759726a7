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

from primitives.vector import vAdd, vDiv, vMult, vSub

SEXPR = '(vSub (vAdd (vMult getTargetPosition myClosestNeighbor) (vSub (vSub myCurVelocity myClosestNeighbor) myClosestNeighbor)) (vDiv (vMult myCurVelocity myClosestNeighbor) (vDiv (vSub (vAdd myCurVelocity myClosestNeighbor) (vAdd myCurVelocity myClosestNeighbor)) (vAdd (vMult (vSub myCurVelocity myClosestNeighbor) (vSub getCenterNeighbors doubleVector)) (vSub (vAdd getTargetPosition myCurVelocity) (vAdd myCurVelocity myClosestNeighbor))))))'
TERMINALS = ('getTargetPosition', 'myClosestNeighbor', 'myCurVelocity', 'getCenterNeighbors', 'doubleVector')
PROGRAM = (
    ('vMult', 0, 'getTargetPosition', 'myClosestNeighbor'),
    ('vSub', 1, 'myCurVelocity', 'myClosestNeighbor'),
    ('vSub', 1, 1, 'myClosestNeighbor'),
    ('vAdd', 0, 0, 1),
    ('vMult', 1, 'myCurVelocity', 'myClosestNeighbor'),
    ('vAdd', 2, 'myCurVelocity', 'myClosestNeighbor'),
    ('vAdd', 3, 'myCurVelocity', 'myClosestNeighbor'),
    ('vSub', 2, 2, 3),
    ('vSub', 3, 'myCurVelocity', 'myClosestNeighbor'),
    ('vSub', 4, 'getCenterNeighbors', 'doubleVector'),
    ('vMult', 3, 3, 4),
    ('vAdd', 4, 'getTargetPosition', 'myCurVelocity'),
    ('vAdd', 5, 'myCurVelocity', 'myClosestNeighbor'),
    ('vSub', 4, 4, 5),
    ('vAdd', 3, 3, 4),
    ('vDiv', 2, 2, 3),
    ('vDiv', 1, 1, 2),
    ('vSub', 0, 0, 1),
)
RESULT = 0


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's (docs/model.md §5)
        tVar0 = vMult(s.getTargetPosition, s.myClosestNeighbor)
        tVar1 = vSub(s.myCurVelocity, s.myClosestNeighbor)
        tVar1 = vSub(tVar1, s.myClosestNeighbor)
        tVar0 = vAdd(tVar0, tVar1)
        tVar1 = vMult(s.myCurVelocity, s.myClosestNeighbor)
        tVar2 = vAdd(s.myCurVelocity, s.myClosestNeighbor)
        tVar3 = vAdd(s.myCurVelocity, s.myClosestNeighbor)
        tVar2 = vSub(tVar2, tVar3)
        tVar3 = vSub(s.myCurVelocity, s.myClosestNeighbor)
        tVar4 = vSub(s.getCenterNeighbors, s.doubleVector)
        tVar3 = vMult(tVar3, tVar4)
        tVar4 = vAdd(s.getTargetPosition, s.myCurVelocity)
        tVar5 = vAdd(s.myCurVelocity, s.myClosestNeighbor)
        tVar4 = vSub(tVar4, tVar5)
        tVar3 = vAdd(tVar3, tVar4)
        tVar2 = vDiv(tVar2, tVar3)
        tVar1 = vDiv(tVar1, tVar2)
        tVar0 = vSub(tVar0, tVar1)
        return tVar0
