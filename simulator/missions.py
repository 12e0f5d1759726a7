"""A map's mission (docs/model.md §4): what the swarm is asked to do, read from the map file.

A map without a ``[mission]`` table is ``kind = "targets"``: its ``targets`` are fixed
points visited in order, as they always were. The other kinds:

- ``"tracking"``: ``targets`` may move. Each entry is a point ``[x, y, z]`` or a table with
  a ``shape``: ``"path"`` (``waypoints``, a ``speed``, ``closed`` or not), ``"circle"`` or
  ``"figure8"`` (``center``, ``radius``, ``period``; in the horizontal x–z plane at the
  centre's height, starting at angle 0). A target is reached where it is at the time.
- ``"guard"``: two teams (simulator.guard_map): raiders from ``start`` strike the
  ``targets`` (fixed points), guards from ``mission.guard_start`` intercept them.
- ``"recon"``: a ``region = {min, max}`` cut into cubic cells of side ``cell``; a cell is
  seen once a live vehicle's centre comes within ``view_radius`` of its centre, and the
  swarm shares what it has seen. There are no targets.

Any mission with targets may carry ``[[events]]``, each at a ``time`` with its own
``targets``: from that step the event's targets are the sequence, every vehicle's current
target its first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from primitives.config_files import reject_unknown
from simulator.errors import SimulationError
from simulator.guard_map import GUARD_KEYS, GuardZone, parse_guard
from simulator.map_fields import MAX_COORDINATE, checked_vector

KINDS = ("targets", "tracking", "recon", "guard")
SHAPES = ("point", "path", "circle", "figure8")  # Targets.shape 0, 1, 2, 3
MAX_CELLS = 1_000_000  # a recon region's cells: each trial keeps a flag per cell
MAX_WAYPOINTS = 10_000
MAX_SPEED = 1e6  # a path's speed: far beyond any vehicle's, and its travel stays finite
MAX_WEIGHT = 1e9  # mission_weight: its term's sum over 10⁷ steps stays finite
_SHAPE_KEYS = {
    "path": ("shape", "waypoints", "speed", "closed"),
    "circle": ("shape", "center", "radius", "period"),
    "figure8": ("shape", "center", "radius", "period"),
}
_MISSION_KEYS = {
    "targets": ("kind",),
    "tracking": ("kind", "mission_weight"),
    "recon": ("kind", "region", "cell", "view_radius", "mission_weight"),
    "guard": GUARD_KEYS,
}


@dataclass(frozen=True)
class Mover:
    """One target and how it moves (where it is at a time: kernels/mission.py, and
    reference/mission.py in numpy)."""

    shape: str  # one of SHAPES
    point: tuple[float, float, float]  # the point, or the centre of a circle or figure eight
    radius: float = 0.0
    period: float = 0.0
    speed: float = 0.0
    closed: bool = False
    waypoints: tuple[tuple[float, float, float], ...] = ()

    @property
    def start(self) -> tuple[float, float, float]:
        """Where the target is at time 0 (a circle starts at angle 0, a figure eight at its
        centre, a path at its first waypoint)."""
        x, y, z = self.point
        return (x + self.radius, y, z) if self.shape == "circle" else self.point

    def travel(self, time: float) -> float:
        """How far the target goes in ``time`` (a figure eight's length summed over 4,096
        points a period)."""
        if self.shape == "point":
            return 0.0
        if self.shape == "path":
            if self.closed:
                return self.speed * time
            lengths = np.linalg.norm(np.diff(np.array(self.waypoints), axis=0), axis=1)
            return min(self.speed * time, float(lengths.sum()))
        if self.shape == "circle":
            return 2 * math.pi * self.radius * time / self.period
        angle = np.linspace(0.0, 2 * math.pi, 4097)
        curve = np.stack([np.sin(angle), np.sin(angle) * np.cos(angle)], axis=1) * self.radius
        lap = float(np.linalg.norm(np.diff(curve, axis=0), axis=1).sum())
        return lap * time / self.period


@dataclass(frozen=True)
class Phase:
    """A target sequence, from ``time`` on (the first phase's time is 0)."""

    time: float
    targets: tuple[Mover, ...]


@dataclass(frozen=True)
class Region:
    """A recon mission's region, cut into cells (docs/model.md §4)."""

    low: tuple[float, float, float]
    high: tuple[float, float, float]
    cell: float
    view_radius: float

    @property
    def counts(self) -> tuple[int, int, int]:
        """Cells along x, y and z: the region's side over the cell's, rounded up."""
        return tuple(  # type: ignore[return-value]
            max(1, math.ceil((h - lo) / self.cell - 1e-9))
            for lo, h in zip(self.low, self.high, strict=True)
        )

    @property
    def cells(self) -> int:
        nx, ny, nz = self.counts
        return nx * ny * nz

    def centres(self) -> np.ndarray:
        """Every cell's centre (cells, 3), cell (ix, iy, iz) at (ix·ny + iy)·nz + iz."""
        nx, ny, nz = self.counts
        ix, iy, iz = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
        index = np.stack([ix, iy, iz], axis=-1).reshape(-1, 3)
        return np.asarray(self.low) + (index + 0.5) * self.cell


@dataclass(frozen=True)
class Mission:
    kind: str = "targets"
    phases: tuple[Phase, ...] = ()
    region: Region | None = None
    # the mission term's price of a vehicle-equivalent not doing the mission, in lost
    # vehicles (docs/model.md §7): 1 prices it as CP prices a vehicle lost
    weight: float = 1.0
    guard: GuardZone | None = None  # a guard mission's (simulator.guard_map)

    @property
    def targets(self) -> tuple[Mover, ...]:
        """Every target of every phase, in order (what Targets holds)."""
        return tuple(t for phase in self.phases for t in phase.targets)

    def starts(self) -> np.ndarray:
        """Where every target is at time 0 (G, 3): a map's ``targets``."""
        return np.array([t.start for t in self.targets], dtype=float).reshape(-1, 3)

    @property
    def moving(self) -> bool:
        return any(t.shape != "point" for t in self.targets)


def check_flight(mission: Mission, dt: float, end: float, name: str) -> None:
    """A SimulationError where the flight (control step ``dt``, end ``end``) cannot fly the
    mission as written: an event at or after its end, in its first half step, or in the same
    step as another; a circle or figure eight going round in under two steps (sampled once a
    step, it would seem to stand still)."""
    ticks = []
    for i, phase in enumerate(mission.phases[1:]):
        where = f"map {name}: events[{i}] at {phase.time:g}"
        tick = round(phase.time / dt)
        if phase.time >= end:
            raise SimulationError(
                f"{where}: expected events before the flight's end {end:g} (its targets would "
                "count but never be given; a shorter --time than the map's?)"
            )
        if tick < 1:
            raise SimulationError(
                f"{where}: expected a time of at least half a step ({dt / 2:g}): the first "
                "step's end is the first an event can take effect at"
            )
        if tick in ticks:
            raise SimulationError(
                f"{where}: expected one event a step (dt {dt:g}): the one before takes effect "
                "in the same step, and would never be given"
            )
        ticks.append(tick)
    for g, target in enumerate(mission.targets):
        if target.shape in ("circle", "figure8") and target.period < 2 * dt:
            raise SimulationError(
                f"map {name}: target {g + 1}: expected a period of at least two steps "
                f"({2 * dt:g}), got {target.period:g}"
            )


def parse_mission(data: dict, where: str, end: float) -> Mission:
    """The mission of a map file's ``data`` (its ``mission``, ``targets`` and ``events``);
    ``end``: the map's time, which events must come before."""
    table = data.get("mission", {"kind": "targets"})
    if not isinstance(table, dict):
        raise SimulationError(f"{where}: field 'mission': expected a table, got {table!r}")
    kind = table.get("kind", "targets")
    if kind not in KINDS:
        raise SimulationError(
            f"{where}: mission.kind: expected one of {', '.join(KINDS)}, got {kind!r}"
        )
    if "unseen_weight" in table:
        raise SimulationError(
            f"{where}: mission.unseen_weight: no longer read: the recon term is priced as "
            "the crash penalty prices a lost vehicle, scaled by mission_weight (default 1; "
            "docs/model.md §7)"
        )
    reject_unknown(table, _MISSION_KEYS[kind], f"{where}: mission ({kind})", SimulationError)
    weight = _weight(table, where) if kind in ("tracking", "recon") else 1.0
    if kind == "recon":
        for key in ("targets", "events"):
            if key in data:
                raise SimulationError(
                    f"{where}: field '{key}': a recon mission has no target sequence (its "
                    f"goal is the region's cells): expected no {key}"
                )
        return Mission("recon", (), _region(table, where), weight)
    if kind == "guard":
        guarded = Phase(0.0, _movers(data.get("targets"), where, "targets", kind))
        return Mission("guard", (guarded,), guard=parse_guard(table, data, where))
    first = Phase(0.0, _movers(data.get("targets"), where, "targets", kind))
    events = data.get("events", [])
    if not isinstance(events, list) or not all(isinstance(e, dict) for e in events):
        raise SimulationError(f"{where}: field 'events': expected a list of tables, got {events!r}")
    phases = [first]
    for i, event in enumerate(events):
        at = f"{where}: field 'events[{i}].time'"
        reject_unknown(event, ("time", "targets"), f"{where}: events[{i}]", SimulationError)
        time = _number(event.get("time"), at, "a time > 0")
        if not time < end:
            raise SimulationError(
                f"{at}: expected a time before the map's time {end:g}, got {time:g}"
            )
        if time <= phases[-1].time:
            raise SimulationError(
                f"{at}: expected events in order of time, after {phases[-1].time:g}, got {time:g}"
            )
        phases.append(
            Phase(time, _movers(event.get("targets"), where, f"events[{i}].targets", kind))
        )
    return Mission(kind, tuple(phases), weight=weight)


def _movers(value: object, where: str, name: str, kind: str) -> tuple[Mover, ...]:
    if not isinstance(value, list) or not value:
        raise SimulationError(f"{where}: field '{name}': expected a non-empty list, got {value!r}")
    movers = []
    for i, entry in enumerate(value):
        at = f"{name}[{i}]"
        if isinstance(entry, dict):
            if kind != "tracking":
                raise SimulationError(
                    f"{where}: field '{at}': a moving target needs mission.kind = "
                    f'"tracking": expected a point [x, y, z], got {entry!r}'
                )
            movers.append(_mover(entry, where, at))
        else:
            movers.append(Mover("point", _point(entry, f"{where}: field '{at}'")))
    return tuple(movers)


def _mover(table: dict, where: str, name: str) -> Mover:
    def field(key: str) -> str:
        return f"{where}: field '{name}.{key}'"

    shape = table.get("shape")
    if not isinstance(shape, str) or shape not in _SHAPE_KEYS:
        raise SimulationError(
            f"{field('shape')}: expected one of {', '.join(_SHAPE_KEYS)}, got {shape!r}"
        )
    reject_unknown(table, _SHAPE_KEYS[shape], f"{where}: field '{name}' ({shape})", SimulationError)
    if shape == "path":
        points = table.get("waypoints")
        if not isinstance(points, list) or not 2 <= len(points) <= MAX_WAYPOINTS:
            raise SimulationError(
                f"{field('waypoints')}: expected a list of 2 to {MAX_WAYPOINTS:,} points, got "
                f"{points!r}"
            )
        waypoints = tuple(_point(p, f"{field('waypoints')}[{j}]") for j, p in enumerate(points))
        closed = table.get("closed", False)
        if not isinstance(closed, bool):
            raise SimulationError(f"{field('closed')}: expected true or false, got {closed!r}")
        loop = np.array(waypoints + (waypoints[:1] if closed else ()))
        if float(np.linalg.norm(np.diff(loop, axis=0), axis=1).sum()) == 0.0:
            raise SimulationError(
                f"{field('waypoints')}: expected a path of some length, got every waypoint at "
                f"{list(waypoints[0])}"
            )
        speed = _number(table.get("speed"), field("speed"), "a speed > 0")
        if speed > MAX_SPEED:
            raise SimulationError(
                f"{field('speed')}: expected at most {MAX_SPEED:g}, got {speed:g}"
            )
        return Mover("path", waypoints[0], speed=speed, closed=closed, waypoints=waypoints)
    centre = _point(table.get("center"), field("center"))
    radius = _number(table.get("radius"), field("radius"), "a radius > 0")
    if max(map(abs, centre)) + radius > MAX_COORDINATE:
        raise SimulationError(
            f"{field('radius')}: expected the {shape} within ±{MAX_COORDINATE:g} (a position's "
            f"rounding grows with its size), got centre {list(centre)} and radius {radius:g}"
        )
    period = _number(table.get("period"), field("period"), "a period > 0")
    return Mover(shape, centre, radius=radius, period=period)


def _region(table: dict, where: str) -> Region:
    box = table.get("region")
    if not isinstance(box, dict) or set(box) != {"min", "max"}:
        raise SimulationError(
            f"{where}: mission.region: expected a table with 'min' and 'max', got {box!r}"
        )
    low = _point(box["min"], f"{where}: mission.region.min")
    high = _point(box["max"], f"{where}: mission.region.max")
    if not all(a < b for a, b in zip(low, high, strict=True)):
        raise SimulationError(
            f"{where}: mission.region: expected min < max on every axis, got {box!r}"
        )
    cell = _number(table.get("cell"), f"{where}: mission.cell", "a cell side > 0")
    view = _number(table.get("view_radius"), f"{where}: mission.view_radius", "a radius > 0")
    sides = [h - lo for lo, h in zip(low, high, strict=True)]
    if cell > max(sides):
        raise SimulationError(
            f"{where}: mission.cell: expected a side no larger than the region's largest "
            f"({max(sides):g}), got {cell:g}"
        )
    region = Region(low, high, cell, view)
    # an axis of more than MAX_CELLS is refused before counting (its count could overflow)
    if max(side / cell for side in sides) > MAX_CELLS or region.cells > MAX_CELLS:
        shown = " × ".join(f"{side / cell:.6g}" for side in sides)
        raise SimulationError(
            f"{where}: mission.region: expected at most {MAX_CELLS:,} cells, got {shown} "
            "(a larger cell)"
        )
    return region


def _weight(table: dict, where: str) -> float:
    weight = _number(
        table.get("mission_weight", 1.0), f"{where}: mission.mission_weight", "a weight > 0"
    )
    if weight > MAX_WEIGHT:
        raise SimulationError(
            f"{where}: mission.mission_weight: expected at most {MAX_WEIGHT:g}, got {weight:g}"
        )
    return weight


def _number(value: object, where: str, expected: str) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not math.isfinite(value)
        or value <= 0
    ):
        raise SimulationError(f"{where}: expected {expected}, got {value!r}")
    return float(value)


def _point(value: object, where: str) -> tuple[float, float, float]:
    return tuple(float(x) for x in checked_vector(value, where))  # type: ignore[return-value]
