"""What simulate refuses before anything is allocated or flown, and the learning
environments (simulator/episode.py) with it: a flight too long or too large for the
machine, a target no vehicle can reach."""

from __future__ import annotations

import numpy as np

from primitives.resources import available_memory, size
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.maps import WorldMap
from simulator.trial import flight_steps

MAX_STEPS = 10_000_000  # about 7 minutes of 20 vehicles; a longer flight is a mistake
MAX_CONTACT_TESTS = 10 * MAX_STEPS  # contact_substeps = 10 (Breve's) over the longest flight
# the point mass's integration steps (steps × physics_substeps): 20 vehicles take 0.3 µs
# a step, so about 5 minutes, as long as the longest flight takes; 100,000,000 substeps
# a step hung a flight of the map's 3,200 steps for hours
MAX_PHYSICS_STEPS = 100 * MAX_STEPS
BYTES_PER_VEHICLE = 4096  # state, senses, the kernels' work arrays and the controller's
BYTES_PER_PAIR = 16  # a pair of vehicles in sensor range, listed each step
BYTES_PER_TRACED = 57  # a vehicle's traced state per step: position, velocity, flags


def check_size(config: SimConfig, world: WorldMap, trials: int, traced: bool) -> None:
    """Refuse, before anything is allocated, a flight of no step, one too long to end, or
    one larger than the memory available (the worst case: every pair in sensor range)."""
    end, steps = flight_steps(config, world)
    if steps < 1 or steps > MAX_STEPS:
        raise SimulationError(
            f"time {end:g} at dt {config.dt:g} is {steps:.4g} steps: expected a simulation "
            f"of 1 to {MAX_STEPS:,} steps"
        )
    _check_substeps(steps, config.contact_substeps, MAX_CONTACT_TESTS, "contact tests")
    if config.dynamics == "point-mass":  # the kinematic model integrates nothing
        _check_substeps(steps, config.physics_substeps, MAX_PHYSICS_STEPS, "integration steps")
    rows, n = trials * config.vehicles, config.vehicles
    need = rows * BYTES_PER_VEHICLE + trials * n * (n - 1) // 2 * BYTES_PER_PAIR
    need += (steps + 1) * rows * BYTES_PER_TRACED if traced else 0
    region = world.mission.region  # each trial's cells seen, and its coverage after each step
    need += trials * (region.cells + 8 * steps) + 24 * region.cells if region else 0
    have = available_memory()
    if need > have:
        raise SimulationError(
            f"{trials} trial(s) of {n} vehicles over {steps:,} steps"
            f"{' with pictures or a trace' if traced else ''} may need {size(need)}, more than "
            f"the {size(have)} of memory available: expected fewer "
            f"{'vehicles' if trials == 1 else 'trials or vehicles'}"
        )


_SUBSTEPS = {"contact tests": "contact_substeps", "integration steps": "physics_substeps"}


def _check_substeps(steps: int, substeps: int, most: int, what: str) -> None:
    """Refuse a flight of more than ``most`` of ``what`` in all, ``substeps`` each step."""
    if steps * substeps > most:
        raise SimulationError(
            f"{steps:,} steps of {substeps:,} {what} each: expected at most {most:,} "
            f"{what} in all (lower {_SUBSTEPS[what]})"
        )


def check_targets(world: WorldMap, config: SimConfig) -> None:
    """Refuse a target that no vehicle can reach without crashing: every point within the
    target radius of its centre lies inside a solid (the ground, a box or a sphere)."""
    for k, target in enumerate(world.targets):
        for what, depth in _depths(world, target):
            if depth >= config.target_radius:
                raise SimulationError(
                    f"map {world.name}: target {k + 1} at {target.tolist()} lies {depth:g} "
                    f"inside {what}: expected a target a vehicle can reach without crashing "
                    f"(within the target radius {config.target_radius:g} of a point outside)"
                )


def _depths(world: WorldMap, point: np.ndarray) -> list[tuple[str, float]]:
    """How far inside each solid ``point`` lies (≤ 0 outside it)."""
    depths = []
    for s, (lo, hi) in enumerate(zip(world.box_min, world.box_max, strict=True)):
        depth = float(np.minimum(point - lo, hi - point).min())
        depths.append(("the ground" if s == 0 else f"box {s}", depth))
    for s, (centre, radius) in enumerate(
        zip(world.sphere_center, world.sphere_radius, strict=True)
    ):
        depths.append((f"sphere {s + 1}", float(radius - np.linalg.norm(point - centre))))
    return depths
