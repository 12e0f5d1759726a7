TERMINALS = ("myCurVelocity",)


def control(s):
    raise ZeroDivisionError("the program divided by zero")
