"""A swarm controller written by `convert` (swarm-gp): regenerate it rather than edit it.

control(s) runs the program SEXPR for every vehicle at once. Each terminal named in
TERMINALS is an attribute of s holding an (n, 3) float array of sensor values, one row per
vehicle; the result is the (n, 3) array of desired velocities.
"""

import numpy as np

from primitives.vector import vAdd, vDiv, vMult, vSub

SEXPR = '(vSub (vSub (vDiv (vDiv (vMult unitVector myClosestNeighbor) getClosestObstacle) (vAdd (vDiv (vDiv myClosestNeighbor doubleVector) myClosestNeighbor) (vSub doubleVector doubleVector))) (vSub (vMult (vDiv myClosestNeighbor (vDiv (vDiv (vDiv myClosestNeighbor doubleVector) getClosestObstacle) (vAdd (vDiv (vDiv myClosestNeighbor doubleVector) myClosestNeighbor) (vSub doubleVector doubleVector)))) (vAdd myClosestNeighbor getClosestObstacle)) (vMult (vDiv getTargetPosition getTargetPosition) (vSub (vMult (vDiv myClosestNeighbor doubleVector) (vAdd myClosestNeighbor getClosestObstacle)) (vMult (vDiv getTargetPosition getTargetPosition) (vDiv getTargetPosition getTargetPosition)))))) (vSub (vMult (vDiv myClosestNeighbor doubleVector) (vAdd myClosestNeighbor getClosestObstacle)) (vMult (vDiv getTargetPosition getTargetPosition) (vSub myCurVelocity (vMult (vDiv myClosestNeighbor doubleVector) (vAdd myClosestNeighbor getClosestObstacle))))))'
TERMINALS = ('unitVector', 'myClosestNeighbor', 'getClosestObstacle', 'doubleVector', 'getTargetPosition', 'myCurVelocity')


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's to judge (SPEC §5)
        tVar0 = vMult(s.unitVector, s.myClosestNeighbor)
        tVar0 = vDiv(tVar0, s.getClosestObstacle)
        tVar1 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar1 = vDiv(tVar1, s.myClosestNeighbor)
        tVar2 = vSub(s.doubleVector, s.doubleVector)
        tVar1 = vAdd(tVar1, tVar2)
        tVar0 = vDiv(tVar0, tVar1)
        tVar1 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar1 = vDiv(tVar1, s.getClosestObstacle)
        tVar2 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar2 = vDiv(tVar2, s.myClosestNeighbor)
        tVar3 = vSub(s.doubleVector, s.doubleVector)
        tVar2 = vAdd(tVar2, tVar3)
        tVar1 = vDiv(tVar1, tVar2)
        tVar1 = vDiv(s.myClosestNeighbor, tVar1)
        tVar2 = vAdd(s.myClosestNeighbor, s.getClosestObstacle)
        tVar1 = vMult(tVar1, tVar2)
        tVar2 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar3 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar4 = vAdd(s.myClosestNeighbor, s.getClosestObstacle)
        tVar3 = vMult(tVar3, tVar4)
        tVar4 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar5 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar4 = vMult(tVar4, tVar5)
        tVar3 = vSub(tVar3, tVar4)
        tVar2 = vMult(tVar2, tVar3)
        tVar1 = vSub(tVar1, tVar2)
        tVar0 = vSub(tVar0, tVar1)
        tVar1 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar2 = vAdd(s.myClosestNeighbor, s.getClosestObstacle)
        tVar1 = vMult(tVar1, tVar2)
        tVar2 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar3 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar4 = vAdd(s.myClosestNeighbor, s.getClosestObstacle)
        tVar3 = vMult(tVar3, tVar4)
        tVar3 = vSub(s.myCurVelocity, tVar3)
        tVar2 = vMult(tVar2, tVar3)
        tVar1 = vSub(tVar1, tVar2)
        tVar0 = vSub(tVar0, tVar1)
        return tVar0
