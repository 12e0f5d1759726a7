"""A swarm controller written by `convert` (swarm-gp): regenerate it rather than edit it.

control(s) runs the program SEXPR for every vehicle at once. Each terminal named in
TERMINALS is an attribute of s holding an (n, 3) float array of sensor values, one row per
vehicle; the result is the (n, 3) array of desired velocities.
"""

import numpy as np

from primitives.vector import vAdd, vMult, vSub

SEXPR = '(vSub (vSub (vAdd (vMult unitVector getCenterNeighbors) getTargetPosition) myClosestNeighbor) myClosestNeighbor)'
TERMINALS = ('unitVector', 'getCenterNeighbors', 'getTargetPosition', 'myClosestNeighbor')


def control(s):
    """Desired velocities, (n, 3), from the sensor arrays on s."""
    with np.errstate(all="ignore"):  # a bad number is the simulator's to judge (SPEC §5)
        tVar0 = vMult(s.unitVector, s.getCenterNeighbors)
        tVar0 = vAdd(tVar0, s.getTargetPosition)
        tVar0 = vSub(tVar0, s.myClosestNeighbor)
        tVar0 = vSub(tVar0, s.myClosestNeighbor)
        return tVar0
