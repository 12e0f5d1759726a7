"""The primitive set shared by the converter, the simulator and the GP engine."""

from primitives.table import (
    CONSTANTS,
    FUNCTIONS,
    PRIMITIVES,
    RECON_TERMINALS,
    ROLE_TERMINALS,
    SETS,
    SWARM_TERMINALS,
    TARGET_TERMINALS,
    TEAM_TERMINALS,
    TERMINALS,
    Primitive,
    PrimitiveSet,
    primitive_set,
    swarm_terminals,
    ungiven_terminals,
)

__all__ = [
    "CONSTANTS",
    "FUNCTIONS",
    "PRIMITIVES",
    "RECON_TERMINALS",
    "ROLE_TERMINALS",
    "SETS",
    "SWARM_TERMINALS",
    "TARGET_TERMINALS",
    "TEAM_TERMINALS",
    "TERMINALS",
    "Primitive",
    "PrimitiveSet",
    "primitive_set",
    "swarm_terminals",
    "ungiven_terminals",
]
