TERMINALS = ("myCurVelocity",)


def control(s):
    rows = [[1.0, 1.0, 1.0] for _ in range(len(s.myCurVelocity))]
    rows[1] = [1.0, 1.0]
    return rows
