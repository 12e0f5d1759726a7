"""A swarm controller written by `convert` (swarm-gp): regenerate it rather than edit it.

control(s) runs the program SEXPR for every vehicle at once. Each terminal named in
TERMINALS is an attribute of s holding an (n, 3) float array of sensor values, one row per
vehicle; the result is the (n, 3) array of desired velocities.

PROGRAM is the same program as data, one row per line of control(s): (function,
destination register, first operand, second operand or None), an int operand a register
tVarN, a str a terminal; the result is register RESULT (or, an str, that terminal). The
simulator runs PROGRAM compiled; control(s) is its reference and gives the same bits.
"""

import numpy as np

from primitives.vector import vAdd, vDiv, vSub

SEXPR = '(vDiv (vSub (vAdd myCurVelocity getTargetPosition) myClosestNeighbor) (vAdd getTargetPosition (vDiv (vAdd (vSub myCurVelocity (vSub getTargetPosition myClosestNeighbor)) myClosestNeighbor) (vSub (vSub (vAdd (vDiv (vSub (vAdd myCurVelocity getTargetPosition) myClosestNeighbor) (vSub unitVector (vAdd (vSub myCurVelocity (vSub getTargetPosition myCurVelocity)) myClosestNeighbor))) getTargetPosition) myClosestNeighbor) myClosestNeighbor))))'
TERMINALS = ('myCurVelocity', 'getTargetPosition', 'myClosestNeighbor', 'unitVector')
PROGRAM = (
    ('vAdd', 0, 'myCurVelocity', 'getTargetPosition'),
    ('vSub', 0, 0, 'myClosestNeighbor'),
    ('vSub', 1, 'getTargetPosition', 'myClosestNeighbor'),
    ('vSub', 1, 'myCurVelocity', 1),
    ('vAdd', 1, 1, 'myClosestNeighbor'),
    ('vAdd', 2, 'myCurVelocity', 'getTargetPosition'),
    ('vSub', 2, 2, 'myClosestNeighbor'),
    ('vSub', 3, 'getTargetPosition', 'myCurVelocity'),
    ('vSub', 3, 'myCurVelocity', 3),
    ('vAdd', 3, 3, 'myClosestNeighbor'),
    ('vSub', 3, 'unitVector', 3),
    ('vDiv', 2, 2, 3),
    ('vAdd', 2, 2, 'getTargetPosition'),
    ('vSub', 2, 2, 'myClosestNeighbor'),
    ('vSub', 2, 2, 'myClosestNeighbor'),
    ('vDiv', 1, 1, 2),
    ('vAdd', 1, 'getTargetPosition', 1),
    ('vDiv', 0, 0, 1),
)
RESULT = 0


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's (docs/model.md §5)
        tVar0 = vAdd(s.myCurVelocity, s.getTargetPosition)
        tVar0 = vSub(tVar0, s.myClosestNeighbor)
        tVar1 = vSub(s.getTargetPosition, s.myClosestNeighbor)
        tVar1 = vSub(s.myCurVelocity, tVar1)
        tVar1 = vAdd(tVar1, s.myClosestNeighbor)
        tVar2 = vAdd(s.myCurVelocity, s.getTargetPosition)
        tVar2 = vSub(tVar2, s.myClosestNeighbor)
        tVar3 = vSub(s.getTargetPosition, s.myCurVelocity)
        tVar3 = vSub(s.myCurVelocity, tVar3)
        tVar3 = vAdd(tVar3, s.myClosestNeighbor)
        tVar3 = vSub(s.unitVector, tVar3)
        tVar2 = vDiv(tVar2, tVar3)
        tVar2 = vAdd(tVar2, s.getTargetPosition)
        tVar2 = vSub(tVar2, s.myClosestNeighbor)
        tVar2 = vSub(tVar2, s.myClosestNeighbor)
        tVar1 = vDiv(tVar1, tVar2)
        tVar1 = vAdd(s.getTargetPosition, tVar1)
        tVar0 = vDiv(tVar0, tVar1)
        return tVar0
