TERMINALS = ("myCurVelocity", "getWeather")


def control(s):
    return s.myCurVelocity
