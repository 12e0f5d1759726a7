"""Hangs: sleeps 1,000 s at its first call (simulate --timeout must end it)."""

import time

TERMINALS = ("myCurVelocity",)


def control(s):
    time.sleep(1000)
    return s.myCurVelocity
