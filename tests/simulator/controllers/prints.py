import os

TERMINALS = ("myCurVelocity",)
print("loading: a print at import")


def control(s):
    print("flying: a print without a newline", end="")
    os.write(1, b"flying: a raw write to fd 1 without a newline")
    return s.myCurVelocity
