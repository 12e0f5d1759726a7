"""`gp`: the steady-state GP engine (`gp evolve`) and the tools around its runs."""

from gp.errors import GPError

__all__ = ["GPError"]
