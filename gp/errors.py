"""The one exception base of the GP engine."""


class GPError(Exception):
    """A GP run cannot go on: bad parameters, a bad run directory, an unreadable checkpoint.

    The message says what was expected and what came. The CLI prints it as ``Error: ...``.
    A failed evaluation is not a GPError: it gets the worst fitness and the run goes on.
    """
