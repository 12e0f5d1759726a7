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

SEXPR = '(vDiv (vSub (vSub (vDiv unitVector (vSub (vMult doubleVector doubleVector) getTargetPosition)) myCurVelocity) (vSub (vSub myClosestNeighbor doubleVector) (vDiv (vMult getTargetPosition myClosestNeighbor) unitVector))) (vAdd (vMult (vSub (vMult (vSub (vAdd (vMult (vSub (vSub doubleVector getCenterNeighbors) (vAdd getClosestObstacle myCurVelocity)) myCurVelocity) (vSub getTargetPosition myCurVelocity)) (vAdd getClosestObstacle myCurVelocity)) (vSub myClosestNeighbor doubleVector)) (vDiv (vMult doubleVector doubleVector) (vMult doubleVector myClosestNeighbor))) (vSub getCenterNeighbors doubleVector)) (vSub (vDiv (vAdd getTargetPosition (vDiv (vSub (vSub (vDiv unitVector (vSub (vAdd (vDiv (vSub unitVector getTargetPosition) getCenterNeighbors) unitVector) getTargetPosition)) myCurVelocity) (vSub (vSub myClosestNeighbor doubleVector) (vDiv (vMult getTargetPosition myClosestNeighbor) unitVector))) (vAdd (vMult (vSub (vMult (vSub (vAdd getTargetPosition myCurVelocity) (vDiv (vAdd getTargetPosition unitVector) (vMult getTargetPosition unitVector))) (vSub myClosestNeighbor doubleVector)) (vDiv (vMult doubleVector doubleVector) (vMult doubleVector myClosestNeighbor))) (vSub getCenterNeighbors doubleVector)) (vSub (vDiv doubleVector doubleVector) (vDiv (vSub (vSub (vSub (vDiv unitVector doubleVector) (vSub getCenterNeighbors getCenterNeighbors)) (vSub (vSub myClosestNeighbor doubleVector) (vDiv (vMult getTargetPosition myClosestNeighbor) unitVector))) (vSub (vSub myClosestNeighbor doubleVector) (vDiv (vDiv (vMult doubleVector doubleVector) (vMult doubleVector myClosestNeighbor)) unitVector))) (vAdd (vMult (vAdd getTargetPosition unitVector) (vMult getTargetPosition unitVector)) (vSub (vDiv doubleVector doubleVector) (vMult doubleVector myClosestNeighbor)))))))) doubleVector) (vMult doubleVector myClosestNeighbor))))'
TERMINALS = ('doubleVector', 'getTargetPosition', 'unitVector', 'myCurVelocity', 'myClosestNeighbor', 'getCenterNeighbors', 'getClosestObstacle')
PROGRAM = (
    ('vMult', 0, 'doubleVector', 'doubleVector'),
    ('vSub', 0, 0, 'getTargetPosition'),
    ('vDiv', 0, 'unitVector', 0),
    ('vSub', 0, 0, 'myCurVelocity'),
    ('vSub', 1, 'myClosestNeighbor', 'doubleVector'),
    ('vMult', 2, 'getTargetPosition', 'myClosestNeighbor'),
    ('vDiv', 2, 2, 'unitVector'),
    ('vSub', 1, 1, 2),
    ('vSub', 0, 0, 1),
    ('vSub', 1, 'doubleVector', 'getCenterNeighbors'),
    ('vAdd', 2, 'getClosestObstacle', 'myCurVelocity'),
    ('vSub', 1, 1, 2),
    ('vMult', 1, 1, 'myCurVelocity'),
    ('vSub', 2, 'getTargetPosition', 'myCurVelocity'),
    ('vAdd', 1, 1, 2),
    ('vAdd', 2, 'getClosestObstacle', 'myCurVelocity'),
    ('vSub', 1, 1, 2),
    ('vSub', 2, 'myClosestNeighbor', 'doubleVector'),
    ('vMult', 1, 1, 2),
    ('vMult', 2, 'doubleVector', 'doubleVector'),
    ('vMult', 3, 'doubleVector', 'myClosestNeighbor'),
    ('vDiv', 2, 2, 3),
    ('vSub', 1, 1, 2),
    ('vSub', 2, 'getCenterNeighbors', 'doubleVector'),
    ('vMult', 1, 1, 2),
    ('vSub', 2, 'unitVector', 'getTargetPosition'),
    ('vDiv', 2, 2, 'getCenterNeighbors'),
    ('vAdd', 2, 2, 'unitVector'),
    ('vSub', 2, 2, 'getTargetPosition'),
    ('vDiv', 2, 'unitVector', 2),
    ('vSub', 2, 2, 'myCurVelocity'),
    ('vSub', 3, 'myClosestNeighbor', 'doubleVector'),
    ('vMult', 4, 'getTargetPosition', 'myClosestNeighbor'),
    ('vDiv', 4, 4, 'unitVector'),
    ('vSub', 3, 3, 4),
    ('vSub', 2, 2, 3),
    ('vAdd', 3, 'getTargetPosition', 'myCurVelocity'),
    ('vAdd', 4, 'getTargetPosition', 'unitVector'),
    ('vMult', 5, 'getTargetPosition', 'unitVector'),
    ('vDiv', 4, 4, 5),
    ('vSub', 3, 3, 4),
    ('vSub', 4, 'myClosestNeighbor', 'doubleVector'),
    ('vMult', 3, 3, 4),
    ('vMult', 4, 'doubleVector', 'doubleVector'),
    ('vMult', 5, 'doubleVector', 'myClosestNeighbor'),
    ('vDiv', 4, 4, 5),
    ('vSub', 3, 3, 4),
    ('vSub', 4, 'getCenterNeighbors', 'doubleVector'),
    ('vMult', 3, 3, 4),
    ('vDiv', 4, 'doubleVector', 'doubleVector'),
    ('vDiv', 5, 'unitVector', 'doubleVector'),
    ('vSub', 6, 'getCenterNeighbors', 'getCenterNeighbors'),
    ('vSub', 5, 5, 6),
    ('vSub', 6, 'myClosestNeighbor', 'doubleVector'),
    ('vMult', 7, 'getTargetPosition', 'myClosestNeighbor'),
    ('vDiv', 7, 7, 'unitVector'),
    ('vSub', 6, 6, 7),
    ('vSub', 5, 5, 6),
    ('vSub', 6, 'myClosestNeighbor', 'doubleVector'),
    ('vMult', 7, 'doubleVector', 'doubleVector'),
    ('vMult', 8, 'doubleVector', 'myClosestNeighbor'),
    ('vDiv', 7, 7, 8),
    ('vDiv', 7, 7, 'unitVector'),
    ('vSub', 6, 6, 7),
    ('vSub', 5, 5, 6),
    ('vAdd', 6, 'getTargetPosition', 'unitVector'),
    ('vMult', 7, 'getTargetPosition', 'unitVector'),
    ('vMult', 6, 6, 7),
    ('vDiv', 7, 'doubleVector', 'doubleVector'),
    ('vMult', 8, 'doubleVector', 'myClosestNeighbor'),
    ('vSub', 7, 7, 8),
    ('vAdd', 6, 6, 7),
    ('vDiv', 5, 5, 6),
    ('vSub', 4, 4, 5),
    ('vAdd', 3, 3, 4),
    ('vDiv', 2, 2, 3),
    ('vAdd', 2, 'getTargetPosition', 2),
    ('vDiv', 2, 2, 'doubleVector'),
    ('vMult', 3, 'doubleVector', 'myClosestNeighbor'),
    ('vSub', 2, 2, 3),
    ('vAdd', 1, 1, 2),
    ('vDiv', 0, 0, 1),
)
RESULT = 0


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's (docs/model.md §5)
        tVar0 = vMult(s.doubleVector, s.doubleVector)
        tVar0 = vSub(tVar0, s.getTargetPosition)
        tVar0 = vDiv(s.unitVector, tVar0)
        tVar0 = vSub(tVar0, s.myCurVelocity)
        tVar1 = vSub(s.myClosestNeighbor, s.doubleVector)
        tVar2 = vMult(s.getTargetPosition, s.myClosestNeighbor)
        tVar2 = vDiv(tVar2, s.unitVector)
        tVar1 = vSub(tVar1, tVar2)
        tVar0 = vSub(tVar0, tVar1)
        tVar1 = vSub(s.doubleVector, s.getCenterNeighbors)
        tVar2 = vAdd(s.getClosestObstacle, s.myCurVelocity)
        tVar1 = vSub(tVar1, tVar2)
        tVar1 = vMult(tVar1, s.myCurVelocity)
        tVar2 = vSub(s.getTargetPosition, s.myCurVelocity)
        tVar1 = vAdd(tVar1, tVar2)
        tVar2 = vAdd(s.getClosestObstacle, s.myCurVelocity)
        tVar1 = vSub(tVar1, tVar2)
        tVar2 = vSub(s.myClosestNeighbor, s.doubleVector)
        tVar1 = vMult(tVar1, tVar2)
        tVar2 = vMult(s.doubleVector, s.doubleVector)
        tVar3 = vMult(s.doubleVector, s.myClosestNeighbor)
        tVar2 = vDiv(tVar2, tVar3)
        tVar1 = vSub(tVar1, tVar2)
        tVar2 = vSub(s.getCenterNeighbors, s.doubleVector)
        tVar1 = vMult(tVar1, tVar2)
        tVar2 = vSub(s.unitVector, s.getTargetPosition)
        tVar2 = vDiv(tVar2, s.getCenterNeighbors)
        tVar2 = vAdd(tVar2, s.unitVector)
        tVar2 = vSub(tVar2, s.getTargetPosition)
        tVar2 = vDiv(s.unitVector, tVar2)
        tVar2 = vSub(tVar2, s.myCurVelocity)
        tVar3 = vSub(s.myClosestNeighbor, s.doubleVector)
        tVar4 = vMult(s.getTargetPosition, s.myClosestNeighbor)
        tVar4 = vDiv(tVar4, s.unitVector)
        tVar3 = vSub(tVar3, tVar4)
        tVar2 = vSub(tVar2, tVar3)
        tVar3 = vAdd(s.getTargetPosition, s.myCurVelocity)
        tVar4 = vAdd(s.getTargetPosition, s.unitVector)
        tVar5 = vMult(s.getTargetPosition, s.unitVector)
        tVar4 = vDiv(tVar4, tVar5)
        tVar3 = vSub(tVar3, tVar4)
        tVar4 = vSub(s.myClosestNeighbor, s.doubleVector)
        tVar3 = vMult(tVar3, tVar4)
        tVar4 = vMult(s.doubleVector, s.doubleVector)
        tVar5 = vMult(s.doubleVector, s.myClosestNeighbor)
        tVar4 = vDiv(tVar4, tVar5)
        tVar3 = vSub(tVar3, tVar4)
        tVar4 = vSub(s.getCenterNeighbors, s.doubleVector)
        tVar3 = vMult(tVar3, tVar4)
        tVar4 = vDiv(s.doubleVector, s.doubleVector)
        tVar5 = vDiv(s.unitVector, s.doubleVector)
        tVar6 = vSub(s.getCenterNeighbors, s.getCenterNeighbors)
        tVar5 = vSub(tVar5, tVar6)
        tVar6 = vSub(s.myClosestNeighbor, s.doubleVector)
        tVar7 = vMult(s.getTargetPosition, s.myClosestNeighbor)
        tVar7 = vDiv(tVar7, s.unitVector)
        tVar6 = vSub(tVar6, tVar7)
        tVar5 = vSub(tVar5, tVar6)
        tVar6 = vSub(s.myClosestNeighbor, s.doubleVector)
        tVar7 = vMult(s.doubleVector, s.doubleVector)
        tVar8 = vMult(s.doubleVector, s.myClosestNeighbor)
        tVar7 = vDiv(tVar7, tVar8)
        tVar7 = vDiv(tVar7, s.unitVector)
        tVar6 = vSub(tVar6, tVar7)
        tVar5 = vSub(tVar5, tVar6)
        tVar6 = vAdd(s.getTargetPosition, s.unitVector)
        tVar7 = vMult(s.getTargetPosition, s.unitVector)
        tVar6 = vMult(tVar6, tVar7)
        tVar7 = vDiv(s.doubleVector, s.doubleVector)
        tVar8 = vMult(s.doubleVector, s.myClosestNeighbor)
        tVar7 = vSub(tVar7, tVar8)
        tVar6 = vAdd(tVar6, tVar7)
        tVar5 = vDiv(tVar5, tVar6)
        tVar4 = vSub(tVar4, tVar5)
        tVar3 = vAdd(tVar3, tVar4)
        tVar2 = vDiv(tVar2, tVar3)
        tVar2 = vAdd(s.getTargetPosition, tVar2)
        tVar2 = vDiv(tVar2, s.doubleVector)
        tVar3 = vMult(s.doubleVector, s.myClosestNeighbor)
        tVar2 = vSub(tVar2, tVar3)
        tVar1 = vAdd(tVar1, tVar2)
        tVar0 = vDiv(tVar0, tVar1)
        return tVar0
