"""A guard mission's own fields (docs/model.md §4): where the guards start, and how near a
guard must come to a raider to intercept it.

The map's ``start`` is the raiders' (team 0's) start cube, its ``targets`` the guarded
points; ``[mission]`` adds ``guard_start``, the guards' (team 1's) start cube's centre, and
optionally ``capture_radius`` (default 1.5). A guard mission has no events and no moving
targets: what is guarded stays where it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from simulator.errors import SimulationError
from simulator.map_fields import MAX_COORDINATE, checked_vector, finite_number

GUARD_KEYS = ("kind", "guard_start", "capture_radius")
# d_min's 1.5: more than two default cones' reach (0.825) plus what two vehicles at 2.5 close
# in a step (0.25), so that a raider is intercepted before its cone can touch a guard's
CAPTURE_RADIUS = 1.5
TEAMS = ("raiders", "guards")  # role 0 and role 1 of a guard mission's swarm


@dataclass(frozen=True)
class GuardZone:
    guard_start: tuple[float, float, float]
    capture_radius: float = CAPTURE_RADIUS


def parse_guard(table: dict, data: dict, where: str) -> GuardZone:
    """The guard fields of a map's ``[mission]`` table (``data``: the whole map file)."""
    if "events" in data:
        raise SimulationError(
            f"{where}: field 'events': a guard mission's targets are what is guarded and "
            "stay as they are: expected no events"
        )
    if "guard_start" not in table:
        raise SimulationError(
            f"{where}: mission.guard_start: expected the guards' start [x, y, z] (the map's "
            "start is the raiders'), got none"
        )
    start = checked_vector(table["guard_start"], f"{where}: mission.guard_start")
    radius = table.get("capture_radius", CAPTURE_RADIUS)
    if not (finite_number(radius) and 0 < radius <= MAX_COORDINATE):
        raise SimulationError(
            f"{where}: mission.capture_radius: expected a radius > 0 (and at most "
            f"{MAX_COORDINATE:g}), got {radius!r}"
        )
    x, y, z = (float(c) for c in start)
    return GuardZone((x, y, z), float(radius))


def starts_apart(zone: GuardZone, raiders: tuple[float, ...], side: float) -> bool:
    """Whether the two start cubes (of side ``side``) are farther apart than the capture
    radius on some axis: else a raider could start intercepted."""
    gap = max(abs(a - b) for a, b in zip(zone.guard_start, raiders, strict=True)) - side
    return math.isfinite(gap) and gap > zone.capture_radius
