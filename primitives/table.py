"""The primitive set (docs/model.md §2), declared once for the converter, simulator and GP.

A terminal is a sensor value that the simulator computes per vehicle; a function is one of
the vector functions declared in :mod:`primitives.functions` (both its forms there). The
named sets are those of the thesis's experiments.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from primitives.functions import FORMS
from primitives.operations import ARRAY_FORMS


@dataclass(frozen=True)
class Primitive:
    """A node type of the GP trees: a name, its arity and what it means."""

    name: str
    arity: int
    doc: str
    fn: Callable[..., np.ndarray] | None = None  # None for terminals: the simulator senses them

    @property
    def is_terminal(self) -> bool:
        return self.arity == 0


TERMINALS: dict[str, Primitive] = {
    p.name: p
    for p in (
        Primitive("myCurVelocity", 0, "own velocity"),
        Primitive("myCurPosition", 0, "own absolute position (early tests only)"),
        Primitive("getAvgVelocity", 0, "mean velocity of the neighbourhood"),
        Primitive("getCenterNeighbors", 0, "mean neighbour position minus own position"),
        Primitive("getTargetPosition", 0, "own current target's centre minus own position"),
        Primitive("myClosestNeighbor", 0, "nearest neighbour's position minus own position"),
        Primitive("getClosestObstacle", 0, "nearest obstacle point in sensor range minus own"),
        Primitive("getAwayVector", 0, "mean (own - other) over neighbours closer than r_crowded"),
        Primitive("getCloserVector", 0, "mean (other - own) over neighbours beyond r_isolated"),
        Primitive("getAvgHeading", 0, "mean unit velocity of the neighbourhood"),
        Primitive(
            "getClosestOtherRole",
            0,
            "nearest neighbour of another role minus own position (a swarm of roles)",
        ),  # fmt: skip
        Primitive(
            "getClosestEnemy",
            0,
            "nearest vehicle of the other team minus own position (a guard mission)",
        ),  # fmt: skip
        Primitive(
            "getNearestUnseen",
            0,
            "nearest recon cell the swarm has not seen minus own position (a recon mission)",
        ),  # fmt: skip
        Primitive("unitVector", 0, "the constant (1, 1, 1)"),
        Primitive("doubleVector", 0, "the constant (2, 2, 2)"),
    )
}

FUNCTIONS: dict[str, Primitive] = {
    f.name: Primitive(f.name, f.arity, f.doc, ARRAY_FORMS[f.name]) for f in FORMS
}

PRIMITIVES: dict[str, Primitive] = {**TERMINALS, **FUNCTIONS}

# Terminals that mean something only in a swarm of roles (simulate refuses them without)
ROLE_TERMINALS = ("getClosestOtherRole",)
# Terminals only a recon mission gives, and those it cannot (it has no targets)
RECON_TERMINALS = ("getNearestUnseen",)
TARGET_TERMINALS = ("getTargetPosition",)
# Terminals only a guard mission (two teams) gives
TEAM_TERMINALS = ("getClosestEnemy",)


def ungiven_terminals(mission_kind: str) -> tuple[str, ...]:
    """The terminals a map's mission of this kind cannot give (simulate refuses a controller
    that senses one, gp a primitive set that holds one)."""
    ungiven = TARGET_TERMINALS if mission_kind == "recon" else RECON_TERMINALS
    return ungiven if mission_kind == "guard" else ungiven + TEAM_TERMINALS


def swarm_terminals(mission_kind: str) -> tuple[str, ...]:
    """Every terminal a swarm of one role senses on a mission of this kind, in the table's
    order (what the learning environments observe when not told)."""
    return tuple(t for t in TERMINALS if t not in ROLE_TERMINALS + ungiven_terminals(mission_kind))


# What a controller senses when it does not say (contract 1), and the set "all": every
# terminal of a swarm of one role on a mission of targets
SWARM_TERMINALS = swarm_terminals("targets")

# Constant terminals: the simulator fills them without sensing anything.
CONSTANTS: dict[str, tuple[float, float, float]] = {
    "unitVector": (1.0, 1.0, 1.0),
    "doubleVector": (2.0, 2.0, 2.0),
}

_F = ("vAdd", "vSub", "vMult", "vDiv")
_T0 = (
    "myCurVelocity",
    "getCenterNeighbors",
    "getTargetPosition",
    "myClosestNeighbor",
    "getClosestObstacle",
    "unitVector",
    "doubleVector",
    "getAvgVelocity",
)


@dataclass(frozen=True)
class PrimitiveSet:
    """The functions and terminals a GP run may use."""

    name: str
    functions: tuple[str, ...]
    terminals: tuple[str, ...]

    def __post_init__(self) -> None:
        for n in self.functions:
            if n not in FUNCTIONS:
                raise ValueError(f"primitive set {self.name!r}: {n!r} is not a function")
        for n in self.terminals:
            if n not in TERMINALS:
                raise ValueError(f"primitive set {self.name!r}: {n!r} is not a terminal")


SETS: dict[str, PrimitiveSet] = {
    s.name: s
    for s in (
        # Test 5: F with T0.
        PrimitiveSet("T0", _F, _T0),
        # Test 6: position-only sensing, no communication needed.
        PrimitiveSet("T1", _F, tuple(t for t in _T0 if t != "getAvgVelocity")),
        # Initial test 1: T0 and myCurPosition, F and vCross.
        PrimitiveSet("test1", (*_F, "vCross"), (*_T0, "myCurPosition")),
        # Test 5 with conditional control: F and ifLess, T0 (the thesis's §5.4.3 asks for it).
        PrimitiveSet("conditional", (*_F, "ifLess"), _T0),
        # Test 5 for a swarm of roles: T0 and the nearest vehicle of another role.
        PrimitiveSet("roles", _F, (*_T0, "getClosestOtherRole")),
        # Test 5 for a recon mission: T0 with the nearest unseen cell for the target.
        PrimitiveSet(
            "recon", _F, tuple("getNearestUnseen" if t == "getTargetPosition" else t for t in _T0)
        ),
        # Test 5 for either team of a guard mission: T0 and the nearest vehicle of the other.
        PrimitiveSet("guard", _F, (*_T0, "getClosestEnemy")),
        # Everything this project implements for a swarm of one role.
        PrimitiveSet("all", tuple(FUNCTIONS), SWARM_TERMINALS),
    )
}


def primitive_set(name: str) -> PrimitiveSet:
    """The named primitive set; ValueError naming the known sets otherwise."""
    try:
        return SETS[name]
    except KeyError:
        known = ", ".join(SETS)
        raise ValueError(f"unknown primitive set {name!r}; expected one of: {known}") from None
