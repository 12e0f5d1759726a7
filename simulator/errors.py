"""The simulator's one exception base: every message says what was expected and what came."""


class SimulationError(Exception):
    """A bad map, configuration or controller, or a controller that failed while flying."""
