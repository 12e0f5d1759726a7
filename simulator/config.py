"""Every parameter of a simulation (SPEC §4–§7), with the SPEC's defaults.

A SimConfig is saved beside results (``to_dict``) and rebuilt from them (``from_dict``).
``time`` is None to take the map's default simulation time.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields

from simulator.errors import SimulationError


@dataclass(frozen=True)
class SimConfig:
    vehicles: int = 20
    time: float | None = None  # None: the map's default (160, or 260 for map3)
    dt: float = 0.05  # control step (Breve's iteration step)
    min_speed: float = 1.0
    max_speed: float = 2.0
    max_accel: float = 2.0
    max_turn: float = 0.25  # radians per control step
    sensor_radius: float = 8.0
    r_crowded: float = 1.0  # getAwayVector
    r_isolated: float = 4.0  # getCloserVector
    beta: float = 0.1  # crash penalty weight
    target_radius: float = 2.5
    cone_radius: float = 0.1
    cone_height: float = 0.8
    start_side: float = 6.0  # side of the start cube
    d_min: float = 1.5  # hand-coded controller: avoid closer than this
    d_comfort: float = 3.0  # hand-coded controller: close in beyond this
    neighbour_search: str = "auto"  # "dense", "kdtree" or "auto" (kdtree above kdtree_from)
    kdtree_from: int = 200  # compiled dense search is faster below; the tree is not O(n²)
    engine: str = "auto"  # "auto": compiled kernels (numba) for dense swarms; "numpy"

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name in ("neighbour_search", "engine", "time"):
                continue
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value > 0):
                raise SimulationError(f"config {f.name}: expected a positive number, got {value}")
        if self.time is not None and not (math.isfinite(self.time) and self.time > 0):
            raise SimulationError(f"config time: expected a positive number, got {self.time}")
        if self.max_speed < self.min_speed:
            raise SimulationError(
                f"config max_speed: expected at least min_speed {self.min_speed}, "
                f"got {self.max_speed}"
            )
        if self.engine not in ("auto", "numpy"):
            raise SimulationError(f"config engine: expected 'auto' or 'numpy', got {self.engine!r}")
        if self.neighbour_search not in ("auto", "dense", "kdtree"):
            raise SimulationError(
                "config neighbour_search: expected 'auto', 'dense' or 'kdtree', "
                f"got {self.neighbour_search!r}"
            )

    @property
    def contact_radius(self) -> float:
        """Radius of the cone's circumscribed sphere about its axis midpoint (its position)."""
        return math.hypot(self.cone_height / 2, self.cone_radius)

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_dict(cls, values: dict) -> SimConfig:
        known = {f.name: f for f in fields(cls)}
        unknown = sorted(set(values) - set(known))
        if unknown:
            raise SimulationError(
                f"config: unknown parameter {unknown[0]!r}; expected one of {', '.join(known)}"
            )
        return cls(**values)

    def replace(self, **changes: object) -> SimConfig:
        return dataclasses.replace(self, **changes)

    def set_from_text(self, key: str, text: str) -> SimConfig:
        """One parameter from the command line's ``--set key=value``."""
        known = {f.name: f for f in fields(self)}
        if key not in known:
            raise SimulationError(
                f"--set {key}: unknown parameter; expected one of {', '.join(known)}"
            )
        current = getattr(self, key)
        try:
            if key in ("neighbour_search", "engine"):
                value: object = text
            elif isinstance(current, int) and not isinstance(current, bool):
                value = int(text)
            else:
                value = float(text)
        except ValueError:
            raise SimulationError(f"--set {key}: expected a number, got {text!r}") from None
        return self.replace(**{key: value})
