"""Appendix D of the thesis, made by hand from tests/converter/golden/appendix-d.tvar: a
controller module without a PROGRAM, flown through control(s)."""

from primitives.vector import vAdd, vDiv, vMult, vSub

SEXPR = "(Appendix D program: see examples/appendix-d.sexpr)"
TERMINALS = (
    "getTargetPosition",
    "myClosestNeighbor",
    "getAvgVelocity",
    "myCurVelocity",
    "unitVector",
    "getClosestObstacle",
)


def control(s):
    tVar0 = vSub(s.getTargetPosition, s.myClosestNeighbor)
    tVar1 = vSub(s.getAvgVelocity, s.myCurVelocity)
    tVar0 = vAdd(tVar0, tVar1)
    tVar1 = vSub(s.getAvgVelocity, s.myCurVelocity)
    tVar1 = vDiv(tVar1, s.getTargetPosition)
    tVar0 = vMult(tVar0, tVar1)
    tVar1 = vSub(s.getTargetPosition, s.myClosestNeighbor)
    tVar2 = vSub(s.getAvgVelocity, s.myCurVelocity)
    tVar1 = vAdd(tVar1, tVar2)
    tVar2 = vSub(s.getAvgVelocity, s.myCurVelocity)
    tVar2 = vDiv(tVar2, s.getTargetPosition)
    tVar1 = vMult(tVar1, tVar2)
    tVar2 = vSub(s.getTargetPosition, s.myClosestNeighbor)
    tVar2 = vDiv(tVar2, s.getTargetPosition)
    tVar3 = vSub(s.getAvgVelocity, s.myCurVelocity)
    tVar3 = vDiv(tVar3, s.getTargetPosition)
    tVar3 = vMult(tVar3, s.unitVector)
    tVar3 = vAdd(tVar3, s.getClosestObstacle)
    tVar3 = vDiv(s.getClosestObstacle, tVar3)
    tVar2 = vAdd(tVar2, tVar3)
    tVar2 = vMult(tVar2, s.getClosestObstacle)
    tVar1 = vMult(tVar1, tVar2)
    tVar0 = vMult(tVar0, tVar1)
    return tVar0
