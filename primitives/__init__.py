"""The primitive set shared by the converter, the simulator and the GP engine."""

from primitives.table import (
    CONSTANTS,
    FUNCTIONS,
    PRIMITIVES,
    SETS,
    TERMINALS,
    Primitive,
    PrimitiveSet,
    primitive_set,
)

__all__ = [
    "CONSTANTS",
    "FUNCTIONS",
    "PRIMITIVES",
    "SETS",
    "TERMINALS",
    "Primitive",
    "PrimitiveSet",
    "primitive_set",
]
