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

from primitives.vector import vAdd, vDiv, vMult, vSub

SEXPR = '(vSub (vDiv (vAdd doubleVector (vMult myClosestNeighbor myClosestNeighbor)) (vAdd (vSub (vDiv (vSub getTargetPosition doubleVector) (vAdd (vMult myCurVelocity myCurVelocity) (vSub doubleVector doubleVector))) (vMult getCenterNeighbors myCurVelocity)) (vMult (vDiv getTargetPosition getTargetPosition) (vSub myCurVelocity getTargetPosition)))) (vSub (vMult (vDiv myClosestNeighbor (vMult myClosestNeighbor myClosestNeighbor)) (vAdd myClosestNeighbor getClosestObstacle)) (vMult (vDiv getTargetPosition getTargetPosition) (vSub myCurVelocity getTargetPosition))))'
TERMINALS = ('myClosestNeighbor', 'doubleVector', 'getTargetPosition', 'myCurVelocity', 'getCenterNeighbors', 'getClosestObstacle')
PROGRAM = (
    ('vMult', 0, 'myClosestNeighbor', 'myClosestNeighbor'),
    ('vAdd', 0, 'doubleVector', 0),
    ('vSub', 1, 'getTargetPosition', 'doubleVector'),
    ('vMult', 2, 'myCurVelocity', 'myCurVelocity'),
    ('vSub', 3, 'doubleVector', 'doubleVector'),
    ('vAdd', 2, 2, 3),
    ('vDiv', 1, 1, 2),
    ('vMult', 2, 'getCenterNeighbors', 'myCurVelocity'),
    ('vSub', 1, 1, 2),
    ('vDiv', 2, 'getTargetPosition', 'getTargetPosition'),
    ('vSub', 3, 'myCurVelocity', 'getTargetPosition'),
    ('vMult', 2, 2, 3),
    ('vAdd', 1, 1, 2),
    ('vDiv', 0, 0, 1),
    ('vMult', 1, 'myClosestNeighbor', 'myClosestNeighbor'),
    ('vDiv', 1, 'myClosestNeighbor', 1),
    ('vAdd', 2, 'myClosestNeighbor', 'getClosestObstacle'),
    ('vMult', 1, 1, 2),
    ('vDiv', 2, 'getTargetPosition', 'getTargetPosition'),
    ('vSub', 3, 'myCurVelocity', 'getTargetPosition'),
    ('vMult', 2, 2, 3),
    ('vSub', 1, 1, 2),
    ('vSub', 0, 0, 1),
)
RESULT = 0


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's (docs/model.md §5)
        tVar0 = vMult(s.myClosestNeighbor, s.myClosestNeighbor)
        tVar0 = vAdd(s.doubleVector, tVar0)
        tVar1 = vSub(s.getTargetPosition, s.doubleVector)
        tVar2 = vMult(s.myCurVelocity, s.myCurVelocity)
        tVar3 = vSub(s.doubleVector, s.doubleVector)
        tVar2 = vAdd(tVar2, tVar3)
        tVar1 = vDiv(tVar1, tVar2)
        tVar2 = vMult(s.getCenterNeighbors, s.myCurVelocity)
        tVar1 = vSub(tVar1, tVar2)
        tVar2 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar3 = vSub(s.myCurVelocity, s.getTargetPosition)
        tVar2 = vMult(tVar2, tVar3)
        tVar1 = vAdd(tVar1, tVar2)
        tVar0 = vDiv(tVar0, tVar1)
        tVar1 = vMult(s.myClosestNeighbor, s.myClosestNeighbor)
        tVar1 = vDiv(s.myClosestNeighbor, tVar1)
        tVar2 = vAdd(s.myClosestNeighbor, s.getClosestObstacle)
        tVar1 = vMult(tVar1, tVar2)
        tVar2 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar3 = vSub(s.myCurVelocity, s.getTargetPosition)
        tVar2 = vMult(tVar2, tVar3)
        tVar1 = vSub(tVar1, tVar2)
        tVar0 = vSub(tVar0, tVar1)
        return tVar0
