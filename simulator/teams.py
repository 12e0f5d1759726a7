"""A guard mission's two teams (docs/model.md §4): who is on which, where each starts and
which target each aims at, and the settings refused before anything flies.

The teams are a swarm of two roles: role 0 the raiders, role 1 the guards (``roles =
[raiders, guards]``; role_max_speed and the other role_ kinds make them differ).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.guard_map import TEAMS, starts_apart
from simulator.maps import WorldMap


class Teams(NamedTuple):
    """The kernels' view of the teams; every array empty without a guard mission."""

    team: np.ndarray  # (n,) int64: each vehicle's team, 0 raiders, 1 guards
    goal: np.ndarray  # (n,) int64: each vehicle's target, its rank in its team mod G
    starts: np.ndarray  # (n, 3): the centre of each vehicle's start cube
    capture_radius: float


def check_teams(config: SimConfig, world: WorldMap) -> None:
    """A SimulationError unless a guard map flies two teams (of at least one vehicle each:
    SimConfig refuses a role of none), scored as the teams are, from start cubes apart;
    nothing to check on another map."""
    zone = world.mission.guard
    if zone is None:
        return
    where = f"map {world.name} (guard)"
    if len(config.roles) != len(TEAMS):
        got = f"roles = {', '.join(map(str, config.roles))}" if config.roles else "no roles"
        raise SimulationError(
            f"{where}: expected two teams, roles = raiders,guards (e.g. --set roles=10,10), "
            f"got {got}"
        )
    if config.fitness != "eq25" or config.fuel_weight or config.time_weight:
        raise SimulationError(
            f"{where}: expected each team's fitness as docs/model.md §7 gives it (fitness "
            f"eq25, no fuel_weight or time_weight), got fitness {config.fitness}, fuel_weight "
            f"{config.fuel_weight:g}, time_weight {config.time_weight:g}"
        )
    if not starts_apart(zone, tuple(world.start.tolist()), config.start_side):
        raise SimulationError(
            f"{where}: expected the guards' start {list(zone.guard_start)} and the raiders' "
            f"{world.start.tolist()} farther apart than the start cubes' side "
            f"{config.start_side:g} plus the capture radius {zone.capture_radius:g} on some "
            "axis, got them nearer (a raider could start intercepted)"
        )


def build_teams(config: SimConfig, world: WorldMap) -> Teams:
    zone = world.mission.guard
    if zone is None:
        return Teams(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3)), 0.0)
    check_teams(config, world)
    team = config.vehicle_roles()
    rank = np.concatenate([np.arange(count) for count in config.roles])
    goal = (rank % len(world.targets)).astype(np.int64)
    starts = np.where((team == 0)[:, None], world.start, np.array(zone.guard_start))
    return Teams(team, goal, np.ascontiguousarray(starts, dtype=float), zone.capture_radius)
