"""A swarm controller written by `convert` (swarm-gp): regenerate it rather than edit it.

control(s) runs the program SEXPR for every vehicle at once. Each terminal named in
TERMINALS is an attribute of s holding an (n, 3) float array of sensor values, one row per
vehicle; the result is the (n, 3) array of desired velocities.
"""

import numpy as np

from primitives.vector import vAdd, vDiv, vMult, vSub

SEXPR = '(vSub (vMult unitVector myClosestNeighbor) (vSub (vMult (vDiv myClosestNeighbor doubleVector) (vAdd myClosestNeighbor getClosestObstacle)) (vMult (vDiv getTargetPosition getTargetPosition) (vAdd unitVector doubleVector))))'
TERMINALS = ('unitVector', 'myClosestNeighbor', 'doubleVector', 'getClosestObstacle', 'getTargetPosition')


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's to judge (SPEC §5)
        tVar0 = vMult(s.unitVector, s.myClosestNeighbor)
        tVar1 = vDiv(s.myClosestNeighbor, s.doubleVector)
        tVar2 = vAdd(s.myClosestNeighbor, s.getClosestObstacle)
        tVar1 = vMult(tVar1, tVar2)
        tVar2 = vDiv(s.getTargetPosition, s.getTargetPosition)
        tVar3 = vAdd(s.unitVector, s.doubleVector)
        tVar2 = vMult(tVar2, tVar3)
        tVar1 = vSub(tVar1, tVar2)
        tVar0 = vSub(tVar0, tVar1)
        return tVar0
