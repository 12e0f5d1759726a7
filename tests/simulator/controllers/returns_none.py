TERMINALS = ("myCurVelocity",)


def control(s):
    return None
