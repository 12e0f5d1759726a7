"""Every parameter of a simulation (docs/model.md §4–§8), with the model's defaults.

A SimConfig is saved beside results (``to_dict``) and rebuilt from them (``from_dict``).
``time`` is None to take the map's default simulation time.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields

import numpy as np

from primitives.config_files import reject_unknown
from simulator.errors import SimulationError
from simulator.map_fields import MAX_COORDINATE

CHOICES = {
    "zeta": ("eq15", "eq15-velocity", "capped-acceleration"),
    "center_sign": ("printed", "toward"),
    "obstacle_sense": ("position", "surface"),
    "tally_over": ("live", "all"),
    "noise_scale": ("absolute", "relative"),
    "pair_crash": ("one", "both"),
    "cone_extent": ("midpoint", "breve"),
    "pair_search": ("auto", "all", "grid"),
    "fitness": ("eq25", "eq31"),
    "ground": ("solid", "penetrable"),
    "dynamics": ("kinematic", "point-mass"),
    "thrust_below_hover": ("refused", "allowed"),
}
INTEGERS = ("vehicles", "contact_substeps", "grid_from", "physics_substeps")
MAY_BE_ZERO = ("sensor_noise", "actuator_noise", "gravity", "drag_linear", "drag_quadratic",
               "gust_sigma", "fuel_weight", "time_weight")  # off at zero  # fmt: skip
ANY_SIGN = ("wind_x", "wind_y", "wind_z")  # finite, of either sign
ROLE_KINDS = ("role_max_speed", "role_sensor_radius", "role_cone_radius", "role_cone_height")
TUPLES = ("roles", *ROLE_KINDS)
# A cone's tip and rim are positions, held to a map's bound: the contact tests multiply
# up to six lengths, which overflow to inf from about 5e51 (the cone then touches nothing),
# and long before that the rounding of its points swamps the gap between two vehicles.
CONE_SIZES = ("cone_radius", "cone_height", "role_cone_radius", "role_cone_height")
FITNESS_TERMS = ("fuel_weight", "time_weight")  # off at zero, and then left out of records


@dataclass(frozen=True)
class SimConfig:
    vehicles: int = 20
    time: float | None = None  # None: the map's default (160, or 260 for map3)
    dt: float = 0.05  # control step (Breve's iteration step)
    min_speed: float = 1.0
    max_speed: float = 2.0
    max_accel: float = 2.0
    max_turn: float = 0.25  # radians per control step
    zeta: str = "eq15"  # the thesis's ζ as printed; "eq15-velocity", "capped-acceleration"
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
    center_sign: str = "printed"  # equation 13's (own − other); "toward": (other − own)
    obstacle_sense: str = "position"  # the nearest solid's position; "surface": its nearest point
    tally_over: str = "live"  # C and D averaged over the live vehicles; "all": over all n
    contact_substeps: int = 1  # contact tests per control step (Breve's 0.005: 10)
    pair_crash: str = "one"  # a touching pair crashes "one" (the lower index) or "both"
    cone_extent: str = "midpoint"  # the position is the axis midpoint; "breve": −h/2 … +h
    pair_search: str = "auto"  # "all" pairs, a "grid" of cells, or "auto" (grid from grid_from)
    grid_from: int = 200  # vehicles per trial from which the grid finds the pairs
    sensor_noise: float = 0.0  # σ of the Gaussian noise on every sensed value (0: none)
    actuator_noise: float = 0.0  # σ of the Gaussian noise on the velocity flown (0: none)
    noise_scale: str = "absolute"  # σ itself, or "relative": σ times the vector's length
    fitness: str = "eq25"  # equations 25–26 (F); "eq31": the initial tests' (C + D)·…·(crashes + 1)
    ground: str = "solid"  # a crash on touch; "penetrable": no obstacle, no crash (tests 1–2)
    # docs/model.md §5's dynamics: "point-mass" flies a mass under thrust, gravity, drag and
    # wind (units: 1 length unit = 1 m, 1 time unit = 1 s, the vehicle's mass 1 kg)
    dynamics: str = "kinematic"
    mass: float = 1.0  # kg
    gravity: float = 9.81  # m/s², along −y
    max_thrust: float = 19.62  # N: twice the hover weight m·g
    thrust_below_hover: str = "refused"  # "allowed": a max_thrust below m·g on purpose
    drag_linear: float = 0.1  # N per m/s of air-relative speed
    drag_quadratic: float = 0.05  # N per (m/s)²
    wind_x: float = 0.0  # m/s, the constant wind
    wind_y: float = 0.0
    wind_z: float = 0.0
    gust_sigma: float = 0.0  # m/s: σ of each gust component (0: no gusts)
    gust_period: float = 5.0  # s: the gusts' time scale (their terms' periods 0.3 … 2.4 of it)
    physics_substeps: int = 4  # integration steps of the point mass per control step
    # optional fitness terms (docs/model.md §7): F + fuel_weight·fuel + time_weight·completion_time
    fuel_weight: float = 0.0
    time_weight: float = 0.0
    # a swarm of roles (a multi-tree controller's): how many vehicles run each program,
    # vehicles 0 … roles[0] − 1 the first; () one program for all
    roles: tuple[int, ...] = ()
    # vehicles of different kinds, one value per role: () every role the model's vehicle
    role_max_speed: tuple[float, ...] = ()  # each role's max_speed
    role_sensor_radius: tuple[float, ...] = ()  # each role's sensor_radius
    role_cone_radius: tuple[float, ...] = ()  # each role's cone_radius
    role_cone_height: tuple[float, ...] = ()  # each role's cone_height

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name in CHOICES or f.name == "time" or f.name in TUPLES:
                continue
            value = getattr(self, f.name)
            if f.name in INTEGERS and (isinstance(value, bool) or not isinstance(value, int)):
                raise SimulationError(f"config {f.name}: expected a whole number, got {value!r}")
            if f.name in ANY_SIGN:
                if not math.isfinite(value):
                    raise SimulationError(f"config {f.name}: expected a finite number, got {value}")
            elif f.name in MAY_BE_ZERO:
                if not (math.isfinite(value) and value >= 0):
                    raise SimulationError(f"config {f.name}: expected a number ≥ 0, got {value}")
            elif not (math.isfinite(value) and value > 0):
                raise SimulationError(f"config {f.name}: expected a positive number, got {value}")
        if self.time is not None and not (math.isfinite(self.time) and self.time > 0):
            raise SimulationError(f"config time: expected a positive number, got {self.time}")
        if self.max_speed < self.min_speed:
            raise SimulationError(
                f"config max_speed: expected at least min_speed {self.min_speed}, "
                f"got {self.max_speed}"
            )
        hover = self.mass * self.gravity
        if (
            self.dynamics == "point-mass"
            and self.max_thrust < hover
            and self.thrust_below_hover == "refused"
        ):
            raise SimulationError(
                f"config max_thrust: expected at least the hover weight mass · gravity = "
                f'{hover:g}, got {self.max_thrust:g} (thrust_below_hover = "allowed" to fly '
                "vehicles that cannot hover)"
            )
        self._check_roles()
        self._check_cone_sizes()
        for name, allowed in CHOICES.items():
            value = getattr(self, name)
            if value not in allowed:
                expected = ", ".join(repr(a) for a in allowed)
                raise SimulationError(f"config {name}: expected one of {expected}, got {value!r}")

    def _check_roles(self) -> None:
        roles = self.roles
        if not isinstance(roles, tuple) or not all(
            isinstance(k, int) and not isinstance(k, bool) and k >= 1 for k in roles
        ):
            raise SimulationError(
                f"config roles: expected vehicle counts (whole numbers ≥ 1), one per role, "
                f"got {roles!r}"
            )
        if roles and sum(roles) != self.vehicles:
            raise SimulationError(
                f"config roles: expected counts that sum to the swarm's {self.vehicles} "
                f"vehicles, got {', '.join(map(str, roles))} (sum {sum(roles)})"
            )
        for name in ROLE_KINDS:
            values = getattr(self, name)
            if not isinstance(values, tuple) or not all(
                isinstance(v, int | float)
                and not isinstance(v, bool)
                and math.isfinite(v)
                and v > 0
                for v in values
            ):
                raise SimulationError(
                    f"config {name}: expected positive numbers, one per role, got {values!r}"
                )
            if values and not roles:
                raise SimulationError(
                    f"config {name}: one value per role: expected roles set too (e.g. "
                    f"roles=15,5), got {', '.join(map(str, values))} and no roles"
                )
            if values and len(values) != len(roles):
                raise SimulationError(
                    f"config {name}: expected one value per role ({len(roles)} roles), got "
                    f"{len(values)}: {', '.join(map(str, values))}"
                )
        slow = [v for v in self.role_max_speed if v < self.min_speed]
        if slow:
            raise SimulationError(
                f"config role_max_speed: expected at least min_speed {self.min_speed}, got "
                f"{slow[0]}"
            )

    def _check_cone_sizes(self) -> None:
        """Refuse a cone larger than a map's coordinates may be (CONE_SIZES)."""
        for name in CONE_SIZES:
            values = getattr(self, name)
            for value in values if isinstance(values, tuple) else (values,):
                if value > MAX_COORDINATE:
                    raise SimulationError(
                        f"config {name}: expected a cone size of at most {MAX_COORDINATE:g}, "
                        f"as a map's coordinates (a position's rounding grows with its size), "
                        f"got {value:g}"
                    )

    @property
    def role_count(self) -> int:
        """Programs the swarm runs: one per role, one when there are no roles."""
        return max(len(self.roles), 1)

    def vehicle_values(self, name: str) -> np.ndarray:
        """Each vehicle's ``name`` (max_speed, sensor_radius) by its role: ``role_NAME``'s
        value for its role, or NAME's for every vehicle where role_NAME is not set."""
        per_role = getattr(self, f"role_{name}")
        if not per_role:
            return np.full(self.vehicles, float(getattr(self, name)))
        return np.asarray(per_role, float)[self.vehicle_roles()]

    def vehicle_roles(self) -> np.ndarray:
        """Each vehicle's role, (vehicles,) integers."""
        if not self.roles:
            return np.zeros(self.vehicles, np.int64)
        return np.repeat(np.arange(len(self.roles), dtype=np.int64), self.roles)

    @property
    def cone_offsets(self) -> tuple[float, float]:
        """Distances from a vehicle's position to its cone's tip and back to its base."""
        return self.offsets_of(self.cone_height)

    def offsets_of(self, h: float) -> tuple[float, float]:
        """:attr:`cone_offsets` of a cone of height ``h`` (a role's own, say)."""
        return (h / 2, h / 2) if self.cone_extent == "midpoint" else (h, h / 2)

    @property
    def uses_grid(self) -> bool:
        """Whether the pairs come from the grid (else from trying all pairs)."""
        if self.pair_search == "auto":
            return self.vehicles >= self.grid_from
        return self.pair_search == "grid"

    def to_dict(self) -> dict:
        """Every parameter; ``roles`` and the fitness terms only when set (records without
        them are those written before they existed)."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        for name in (*TUPLES, *FITNESS_TERMS):
            if not values[name]:
                del values[name]
        return values

    @classmethod
    def from_dict(cls, values: dict) -> SimConfig:
        reject_unknown(
            values, [f.name for f in fields(cls)], "config", SimulationError, "parameter"
        )
        lists = {k: tuple(v) for k, v in values.items() if k in TUPLES and isinstance(v, list)}
        values = {**values, **lists}  # as JSON and TOML write a tuple
        return cls(**values)

    def replace(self, **changes: object) -> SimConfig:
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]
