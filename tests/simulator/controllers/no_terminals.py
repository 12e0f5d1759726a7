"""Without TERMINALS a module gets every GP terminal (contract 1)."""


def control(s):
    return (
        s.getAvgHeading
        + s.getAwayVector
        + s.getCloserVector
        + s.myCurPosition * 0
        + s.myCurVelocity
    )
