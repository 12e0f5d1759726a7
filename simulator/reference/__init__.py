"""The simulator's engine of reference, in plain numpy: the test oracle of simulator.kernels.

Module for module and function for function it mirrors the kernels (pairs, geometry,
contact, sense, dynamics, collide, mission, step), so a test can fly a whole trial with
either (``trial.Flight(..., engine=reference)``) and compare. Nothing in production uses
it; its cone contact comes from an unrelated method (alternating projections), so it tests
the kernels' GJK too.
"""

from collections.abc import Callable

from simulator.kernels.sense import SENSE_ROWS
from simulator.reference.collide import touching_rows
from simulator.reference.geometry import static_distances
from simulator.reference.pairs import find_pairs
from simulator.reference.sense import sense_all
from simulator.reference.step import fly_step, sense_step


def bind(function: Callable, *example_args: object) -> Callable:
    """As kernels.bind; plain functions need no binding."""
    return function


__all__ = [
    "SENSE_ROWS",
    "bind",
    "find_pairs",
    "fly_step",
    "sense_all",
    "sense_step",
    "static_distances",
    "touching_rows",
]
