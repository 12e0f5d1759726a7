import sys

TERMINALS = ("myCurVelocity",)


def control(s):
    sys.exit(0)
