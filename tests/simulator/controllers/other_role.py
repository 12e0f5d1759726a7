"""Seeks the target and closes in on the nearest vehicle of another role (a swarm of roles)."""

SEXPR = "(vAdd getTargetPosition getClosestOtherRole)"
TERMINALS = ("getTargetPosition", "getClosestOtherRole")


def control(s):
    return s.getTargetPosition + s.getClosestOtherRole
