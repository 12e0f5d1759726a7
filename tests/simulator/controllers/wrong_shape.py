TERMINALS = ("myCurVelocity",)


def control(s):
    return s.myCurVelocity[:, :2]
