"""Flies straight on: returns its input array itself (the simulator must tolerate aliasing)."""

SEXPR = "myCurVelocity"
TERMINALS = ("myCurVelocity",)


def control(s):
    return s.myCurVelocity
