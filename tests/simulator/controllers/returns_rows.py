TERMINALS = ("myCurVelocity",)


def control(s):
    return [tuple(row) for row in s.myCurVelocity.tolist()]
