"""Maps as data files: targets, start origin, default time, optional obstacles (docs/model.md §4).

A map file is TOML::

    name = "mine"            # optional, defaults to the file's stem
    time = 160.0             # default simulation time
    start = [0, 0, 0]        # start origin (centre of the start cube)
    targets = [[15, 0, 15], [-15, 5, 15]]
    ground = {min = [-100, -7, -100], max = [100, -3, 100]}   # optional, the model's by default
    [[boxes]]                # optional static obstacles
    min = [2, -3, 2]
    max = [4, 10, 4]
    [[spheres]]
    center = [0, 10, 0]
    radius = 2.0

and optionally a ``[mission]`` with ``[[events]]`` (simulator.missions): moving targets,
a region to reconnoitre, target sequences that change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from primitives.config_files import load_toml, reject_unknown
from simulator.errors import SimulationError
from simulator.map_fields import checked_vector as _vector
from simulator.missions import Mission, parse_mission

MAP_DIR = Path(__file__).parent / "maps"
MAP_NAMES = tuple(sorted(p.stem for p in MAP_DIR.glob("*.toml")))
GROUND_MIN = [-100.0, -7.0, -100.0]
GROUND_MAX = [100.0, -3.0, 100.0]
_KNOWN_KEYS = (
    "name",
    "time",
    "start",
    "targets",
    "ground",
    "boxes",
    "spheres",
    "mission",
    "events",
)


@dataclass(frozen=True)
class WorldMap:
    name: str
    time: float
    start: np.ndarray  # (3,)
    targets: np.ndarray  # (G, 3): every target of every phase where it is at time 0
    box_min: np.ndarray  # (B, 3); row 0 is the ground
    box_max: np.ndarray  # (B, 3)
    sphere_center: np.ndarray  # (S, 3)
    sphere_radius: np.ndarray  # (S,)
    mission: Mission = Mission()

    @property
    def path_length(self) -> float:
        """L: the polyline from the start origin through the targets in order (as at time
        0), plus how far the moving ones go in the map's time; for recon, from the start to
        the nearest cell's centre and then one cell's side for each other cell (a sweep
        through every cell)."""
        region = self.mission.region
        if region is not None:
            centres = region.centres()
            nearest = float(np.linalg.norm(centres - self.start, axis=1).min())
            return nearest + (region.cells - 1) * region.cell
        points = np.vstack([self.start, self.targets])
        length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
        if self.mission.moving:
            length += sum(t.travel(self.time) for t in self.mission.targets)
        return length

    def to_dict(self) -> dict:
        """Contract 2's ``map`` object: what a reader needs to score or normalise a result."""
        return {
            "name": self.name,
            "time": self.time,
            "path_length": self.path_length,
            "start": self.start.tolist(),
            "targets": self.targets.tolist(),
            **(
                self._mission_dict()
                if self.mission.kind != "targets" or self.mission.moving
                else {}
            ),
        }

    def _mission_dict(self) -> dict:
        """What a reader of a mission's results needs besides: its kind, how far from the
        start any target goes (at most), the mission term's weight (§7), a guard mission's
        guards' start and capture radius."""
        zone = self.mission.guard
        extra: dict[str, object] = {"mission_weight": self.mission.weight}
        if zone:
            extra = {"guard_start": list(zone.guard_start), "capture_radius": zone.capture_radius}
        return {"mission": self.mission.kind, "target_reach": self.target_reach, **extra}

    @property
    def target_reach(self) -> float:
        """The farthest from the start any target goes in the flight (a bound: a circle's or
        figure eight's centre's distance plus its radius, a path's farthest waypoint)."""
        reach = 0.0
        for t in self.mission.targets:
            points = np.array(t.waypoints or (t.point,), dtype=float)
            far = float(np.linalg.norm(points - self.start, axis=1).max())
            reach = max(reach, far + (t.radius if t.shape in ("circle", "figure8") else 0.0))
        return reach


def load_map(name_or_path: str | Path) -> WorldMap:
    """A shipped map by name (baseline, map2, map3) or a map file by path."""
    text = str(name_or_path)
    path = MAP_DIR / f"{text}.toml" if text in MAP_NAMES else Path(text)
    if not path.is_file():
        raise SimulationError(
            f"map {text!r}: expected one of {', '.join(MAP_NAMES)} or a map file path; no such file"
        )
    return parse_map(load_toml(path, "map file", SimulationError), path)


def parse_map(data: dict, path: Path) -> WorldMap:
    where = f"map file {path}"
    reject_unknown(data, _KNOWN_KEYS, where, SimulationError)
    boxes = [_box(b, f"{where}: boxes[{i}]") for i, b in enumerate(_tables(data, "boxes", where))]
    ground = _box(data.get("ground", {"min": GROUND_MIN, "max": GROUND_MAX}), f"{where}: ground")
    spheres = [
        _sphere(s, f"{where}: spheres[{i}]") for i, s in enumerate(_tables(data, "spheres", where))
    ]
    all_boxes = [ground, *boxes]
    name = _name(data, path, where)
    time = _positive(data.get("time"), f"{where}: field 'time'")
    start = _vector(data.get("start"), f"{where}: field 'start'")
    mission = parse_mission(data, where, time)
    return WorldMap(
        name=name,
        time=time,
        start=start,
        targets=mission.starts(),
        box_min=np.array([b[0] for b in all_boxes]),
        box_max=np.array([b[1] for b in all_boxes]),
        sphere_center=np.array([s[0] for s in spheres]).reshape(-1, 3),
        sphere_radius=np.array([s[1] for s in spheres], dtype=float),
        mission=mission,
    )


def _name(data: dict, path: Path, where: str) -> str:
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise SimulationError(f"{where}: field 'name': expected a string, got {name!r}")
    return name


def _positive(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SimulationError(f"{where}: expected a positive number, got {value!r}")
    if not (math.isfinite(value) and value > 0):
        raise SimulationError(f"{where}: expected a positive number, got {value!r}")
    return float(value)


def _tables(data: dict, key: str, where: str) -> list:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise SimulationError(f"{where}: field '{key}': expected a list of tables, got {value!r}")
    return value


def _box(table: object, where: str) -> tuple[np.ndarray, np.ndarray]:
    if not isinstance(table, dict) or set(table) != {"min", "max"}:
        raise SimulationError(f"{where}: expected a table with 'min' and 'max', got {table!r}")
    lo = _vector(table["min"], f"{where}.min")
    hi = _vector(table["max"], f"{where}.max")
    if not np.all(lo < hi):
        raise SimulationError(f"{where}: expected min < max on every axis, got {table!r}")
    return lo, hi


def _sphere(table: dict, where: str) -> tuple[np.ndarray, float]:
    if not isinstance(table, dict) or set(table) != {"center", "radius"}:
        raise SimulationError(
            f"{where}: expected a table with 'center' and 'radius', got {table!r}"
        )
    return _vector(table["center"], f"{where}.center"), _positive(
        table["radius"], f"{where}.radius"
    )
