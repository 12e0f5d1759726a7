"""The named inputs of the step kernels, built from a SimConfig and a map in one place.

Kernels (simulator/kernels) and their numpy reference (simulator/reference) take these
named tuples: numba compiles a NamedTuple's fields by name, so no kernel indexes a
positional pack of parameters.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from simulator.config import SimConfig
from simulator.maps import WorldMap
from simulator.missions import SHAPES, Mission, check_flight
from simulator.teams import Teams, build_teams

BREVE_STEP = 0.05  # the thesis's accumulation step: weights and penalties are per 0.05
CAUSES = ("ground", "obstacle", "vehicle")  # crash_cause 1, 2, 3 (0: not crashed)
ZETA_RULES = ("eq15", "eq15-velocity", "capped-acceleration")  # Motion.zeta 0, 1, 2


class Motion(NamedTuple):
    """docs/model.md §5 step 3: the thesis's constraint ζ, and the control step."""

    dt: float
    max_accel: float
    max_turn: float
    min_speed: float
    max_speed: float  # the fastest vehicle's (every vehicle's where speeds is empty)
    cos_turn: float  # cos(max_turn), computed once rather than per vehicle and step
    sin_turn: float
    zeta: int  # which reading of ζ: an index of ZETA_RULES
    speeds: np.ndarray  # (n,) each vehicle's max speed by its role; empty: all max_speed


class Body(NamedTuple):
    """The vehicle's cone about its position, and how contact is tested (docs/model.md §6)."""

    tip: float  # distance from the position to the tip, along the velocity
    base: float  # distance from the position back to the base disc's centre
    radius: float  # the base disc's radius
    bound: float  # radius of a sphere about the position holding the whole cone
    substeps: int  # contact tests per control step, evenly spaced, the last at its end
    both_crash: bool  # a touching pair crashes both vehicles, not only the lower index
    # (n, 4) each vehicle's tip, base, radius and bound by its role (role_cone_radius,
    # role_cone_height); empty (0, 4): every vehicle's the above, which are then the
    # largest of the roles' (the bound finds the pairs that may touch)
    kinds: np.ndarray


class Sensing(NamedTuple):
    """docs/model.md §2 and §8: the radii that define the neighbourhood sets."""

    radius: float  # the longest sensor's (every vehicle's where radii is empty)
    r_crowded: float
    r_isolated: float
    d_min: float
    d_comfort: float
    center_sign: float  # centerVector is center_sign · mean(other − own): −1 as printed
    obstacle_position: bool  # getClosestObstacle: the solid's position, else its nearest point
    radii: np.ndarray  # (n,) each vehicle's sensor radius by its role; empty: all radius
    roles: np.ndarray  # (n,) each vehicle's role (getClosestOtherRole); empty: no roles
    within_team: bool  # a guard mission: the neighbour senses see only the vehicle's own role


class Solids(NamedTuple):
    """The map's solids: boxes (row 0 the ground, unless it is penetrable and left out) and
    spheres; there may be none."""

    box_min: np.ndarray  # (B, 3)
    box_max: np.ndarray  # (B, 3)
    sphere_center: np.ndarray  # (S, 3)
    sphere_radius: np.ndarray  # (S,)
    position: np.ndarray  # (B + S, 3): each solid's position, a box's centre, a sphere's centre
    ground: bool  # box 0 is the ground (a crash on it is a ground crash)


# Scoring.mission 0, 1, 2, 3 (simulator.missions)
MISSIONS = ("targets", "tracking", "recon", "guard")


class Targets(NamedTuple):
    """The target sequences (docs/model.md §4): each target's shape, and the phases (the
    first sequence, then each event's) as index ranges of them. kernels/mission.py says
    where a target is at a time."""

    point: np.ndarray  # (G, 3): a point target's position, a circle's or figure eight's centre
    shape: np.ndarray  # (G,) int64: an index of missions.SHAPES
    radius: np.ndarray  # (G,) a circle's or figure eight's
    period: np.ndarray  # (G,)
    speed: np.ndarray  # (G,) a path's
    path_first: np.ndarray  # (G,) int64: a path's first row of waypoints, and its rows (a
    path_rows: np.ndarray  # (G,) int64   closed one's last is its first waypoint again)
    waypoints: np.ndarray  # (W, 3)
    along: np.ndarray  # (W,) arc length from its path's first waypoint
    closed: np.ndarray  # (G,) bool: a path that goes round and round, else stops at its end
    phase_tick: np.ndarray  # (P,) int64: the step from whose end each phase holds
    phase_first: np.ndarray  # (P,) int64: its first target
    phase_last: np.ndarray  # (P,) int64: its last
    moving: bool  # some target moves


class Recon(NamedTuple):
    """A recon mission's region of cells (cells 0 without one)."""

    low: np.ndarray  # (3,) the region's lowest corner
    side: float  # a cell's side
    counts: (
        np.ndarray
    )  # (3,) int64: cells along x, y, z (cell (ix, iy, iz) is (ix·ny + iy)·nz + iz)
    view_radius: float
    cells: int


class Scoring(NamedTuple):
    """docs/model.md §7: the mission and how each step is weighted."""

    targets: Targets
    target_radius: float
    weight: float  # dt / 0.05
    over_all: bool  # C and D averaged over all n vehicles (the crashed adding 0), else the live
    mission: int  # an index of MISSIONS
    recon: Recon
    # the mission term's price of a vehicle-equivalent not doing the mission per 0.05 time
    # units: mission_weight · β · L, what CP charges for a vehicle lost (§7)
    worth: float
    teams: Teams  # a guard mission's (simulator.teams)


class State(NamedTuple):
    """The swarm's arrays, changed in place by the step kernel."""

    pos: np.ndarray  # (K, n, 3)
    vel: np.ndarray  # (K, n, 3)
    alive: np.ndarray  # (K, n) bool
    reached: np.ndarray  # (K, n) int64: each vehicle's current target (Targets' index)
    aim: np.ndarray  # (K, n, 3): where that target is now
    seen: np.ndarray  # (K, cells) bool: the recon cells each trial's swarm has seen


class Tally(NamedTuple):
    """Each trial's running sums, changed in place by the step kernel."""

    center: np.ndarray  # (K,) C so far
    target: np.ndarray  # (K,) D so far
    crash_time: np.ndarray  # (K, n), NaN while flying
    crash_cause: np.ndarray  # (K, n) int64: 0 flying, else 1 + index in CAUSES
    hits: np.ndarray  # (K, n) int64: targets each vehicle has reached
    within: np.ndarray  # (K, n) int64: steps each ended within the target radius of its target
    fuel: np.ndarray  # (K,) Σ ‖a‖·dt over the vehicles and steps: the control effort applied
    done: np.ndarray  # (K,) when the mission was done (NaN: not yet)
    mission: np.ndarray  # (K,) the mission term so far: U on recon, A on tracking (§7)
    seen_count: np.ndarray  # (K,) int64: cells seen (recon)
    coverage: np.ndarray  # (K, steps) the share of cells seen after each step (recon; else (K, 0))
    # a guard mission's (else (K, 0)): each team's C and D so far, and each vehicle's fate
    team_center: np.ndarray  # (K, 2)
    team_target: np.ndarray  # (K, 2)
    fate: np.ndarray  # (K, n) int64: 0 flying or crashed, 1 struck a target, 2 intercepted
    fate_time: np.ndarray  # (K, n): when (NaN: neither)


class Noise(NamedTuple):
    """Sensor and actuator noise (kernels/noise.py): off where σ is 0."""

    sensor: float  # σ on every sensed value
    actuator: float  # σ on the velocity flown
    relative: bool  # σ times each vector's length
    keys: np.ndarray  # (K,) int64: each trial's key, drawn from its generator at the start


class Physics(NamedTuple):
    """docs/model.md §5's point mass (``dynamics = "point-mass"``; off: kinematic)."""

    point_mass: bool
    mass: float
    gravity: float  # along −y
    max_thrust: float
    drag_linear: (
        float  # drag force −(drag_linear + drag_quadratic·‖u‖)·u, u the air-relative velocity
    )
    drag_quadratic: float
    wind: np.ndarray  # (3,) the constant wind
    gust_sigma: float  # σ of each gust component; 0: none
    gust_omega: np.ndarray  # (GUST_TERMS,) angular frequencies of the gusts' terms
    gusts: np.ndarray  # (K·n, 2, GUST_TERMS, 3): each row's amplitudes, drawn per trial
    substeps: int  # integration steps per control step


class Inputs(NamedTuple):
    motion: Motion
    body: Body
    sensing: Sensing
    solids: Solids
    scoring: Scoring
    pair_radius: float  # pairs farther apart than this neither sense nor touch each other
    touch_radius: float  # pairs farther apart than this at a step's start cannot touch in it
    start: np.ndarray  # (3,) the start cube's centre
    noise: Noise
    physics: Physics


def _by_role(config: SimConfig, name: str) -> np.ndarray:
    """Each vehicle's ``name`` where its roles' differ (``role_NAME``), else empty."""
    if not getattr(config, f"role_{name}"):
        return np.zeros(0)
    return np.ascontiguousarray(config.vehicle_values(name))


def _cones(config: SimConfig) -> np.ndarray:
    """Each vehicle's cone (tip, base, radius, bound) where the roles' differ, else empty."""
    if not (config.role_cone_radius or config.role_cone_height):
        return np.zeros((0, 4))
    radius, height = config.vehicle_values("cone_radius"), config.vehicle_values("cone_height")
    rows = []
    for r, h in zip(radius, height, strict=True):
        tip, base = config.offsets_of(float(h))
        rows.append((tip, base, float(r), max(tip, math.hypot(base, float(r)))))
    return np.ascontiguousarray(rows, dtype=float)


def build_inputs(config: SimConfig, world: WorldMap) -> Inputs:
    check_flight(world.mission, config.dt, flight_end(config, world), world.name)
    tip, base = config.cone_offsets
    bound = max(tip, math.hypot(base, config.cone_radius))
    cones = _cones(config)
    if cones.size:  # the largest: the pair search's and the step's reach
        tip, base, radius, bound = (float(c) for c in cones.max(axis=0))
    else:
        radius = config.cone_radius
    body = Body(
        tip,
        base,
        radius,
        bound,
        config.contact_substeps,
        config.pair_crash == "both",
        cones,
    )
    speeds, radii = _by_role(config, "max_speed"), _by_role(config, "sensor_radius")
    motion = Motion(
        config.dt,
        config.max_accel,
        config.max_turn,
        config.min_speed,
        float(speeds.max()) if speeds.size else config.max_speed,
        math.cos(config.max_turn),
        math.sin(config.max_turn),
        ZETA_RULES.index(config.zeta),
        speeds,
    )
    sensing = Sensing(
        float(radii.max()) if radii.size else config.sensor_radius,
        config.r_crowded,
        config.r_isolated,
        config.d_min,
        config.d_comfort,
        -1.0 if config.center_sign == "printed" else 1.0,
        config.obstacle_sense == "position",
        radii,
        config.vehicle_roles() if config.roles else np.zeros(0, np.int64),
        world.mission.kind == "guard",
    )
    solids = build_solids(world, config.ground == "solid")
    scoring = Scoring(
        build_targets(world.mission, config.dt),
        config.target_radius,
        config.dt / BREVE_STEP,
        config.tally_over == "all",
        MISSIONS.index(world.mission.kind),
        build_recon(world.mission),
        world.mission.weight * config.beta * world.path_length,
        build_teams(config, world),
    )
    reach = 2 * bound + 2 * motion.max_speed * config.dt  # a pair that can touch this step
    pair_radius = max(sensing.radius, reach)
    # with a margin for the rounding of positions as far out as a flight can go (a
    # position's last bit is 1.5e-8 at 1e8): a pair the rounded move brings within reach is
    # never dropped
    starts = np.vstack([world.start, scoring.teams.starts])  # a guard mission's two
    farthest = float(np.abs(starts).max()) + config.start_side
    farthest += motion.max_speed * flight_end(config, world)
    touch_radius = reach * (1 + 1e-9) + 1e-14 * farthest
    noise = Noise(
        config.sensor_noise,
        config.actuator_noise,
        config.noise_scale == "relative",
        np.zeros(0, np.int64),  # drawn per trial by with_noise_keys
    )
    start = world.start.copy()
    physics = build_physics(config)
    if physics.point_mass:  # no speed limit binds a mass: every listed pair is tested
        touch_radius = pair_radius
    return Inputs(
        motion, body, sensing, solids, scoring, pair_radius, touch_radius, start, noise, physics
    )


def build_targets(mission: Mission, dt: float) -> Targets:
    movers = mission.targets
    rows: list[tuple[float, float, float]] = []
    first, count, along = [], [], []
    for t in movers:
        first.append(len(rows))
        path = list(t.waypoints) + (list(t.waypoints[:1]) if t.closed else [])
        count.append(len(path))
        rows += path
        if path:
            lengths = np.linalg.norm(np.diff(np.array(path), axis=0), axis=1)
            along += [0.0, *np.cumsum(lengths).tolist()]
    starts = [round(p.time / dt) for p in mission.phases]
    sizes = np.cumsum([len(p.targets) for p in mission.phases])
    return Targets(
        np.array([t.point for t in movers], dtype=float).reshape(-1, 3),
        np.array([SHAPES.index(t.shape) for t in movers], np.int64),
        np.array([t.radius for t in movers], dtype=float),
        np.array([t.period for t in movers], dtype=float),
        np.array([t.speed for t in movers], dtype=float),
        np.array(first, np.int64),
        np.array(count, np.int64),
        np.array(rows, dtype=float).reshape(-1, 3),
        np.array(along, dtype=float),
        np.array([t.closed for t in movers], bool),
        np.array(starts, np.int64),
        np.array([0, *sizes[:-1]], np.int64) if len(sizes) else np.zeros(0, np.int64),
        np.array(sizes - 1, np.int64) if len(sizes) else np.zeros(0, np.int64),
        mission.moving,
    )


def build_recon(mission: Mission) -> Recon:
    region = mission.region
    if region is None:
        return Recon(np.zeros(3), 1.0, np.zeros(3, np.int64), 0.0, 0)
    return Recon(
        np.array(region.low, dtype=float),
        region.cell,
        np.array(region.counts, np.int64),
        region.view_radius,
        region.cells,
    )


GUST_FREQUENCIES = (0.41, 0.83, 1.57, 3.11)  # × 2π / gust_period: a gust's terms (kernels/physics)
GUST_TERMS = len(GUST_FREQUENCIES)


def build_physics(config: SimConfig) -> Physics:
    # periods of about 2.4, 1.2, 0.64 and 0.32 gust_period: roughly octaves apart, and
    # incommensurate, so that their sum never repeats
    omega = 2 * math.pi / config.gust_period * np.array(GUST_FREQUENCIES)
    return Physics(
        config.dynamics == "point-mass",
        config.mass,
        config.gravity,
        config.max_thrust,
        config.drag_linear,
        config.drag_quadratic,
        np.array([config.wind_x, config.wind_y, config.wind_z], dtype=float),
        config.gust_sigma,
        omega,
        np.zeros((0, 2, GUST_TERMS, 3)),  # drawn per trial by with_noise_keys
        config.physics_substeps,
    )


def build_solids(world: WorldMap, solid_ground: bool = True) -> Solids:
    """The map's solids; without the ground (box 0) when ``solid_ground`` is False."""
    first = 0 if solid_ground else 1
    box_min = np.ascontiguousarray(world.box_min[first:], dtype=float).reshape(-1, 3)
    box_max = np.ascontiguousarray(world.box_max[first:], dtype=float).reshape(-1, 3)
    sphere_center = np.ascontiguousarray(world.sphere_center.reshape(-1, 3), dtype=float)
    position = np.concatenate([(box_min + box_max) / 2, sphere_center])
    radius = np.ascontiguousarray(world.sphere_radius, dtype=float)
    return Solids(box_min, box_max, sphere_center, radius, position, solid_ground)


def flight_end(config: SimConfig, world: WorldMap) -> float:
    """The flight's end time: the configuration's, else the map's."""
    return config.time if config.time is not None else world.time


def with_noise_keys(inputs: Inputs, rngs: list[np.random.Generator]) -> Inputs:
    """``inputs`` with each trial's noise key, drawn from its generator after its start;
    nothing is drawn without noise or gusts, so a noiseless trial's draws stay as they were
    (the gusts' amplitudes come from the key: kernels.physics.with_gusts)."""
    gusty = inputs.physics.point_mass and inputs.physics.gust_sigma > 0
    if inputs.noise.sensor == 0 and inputs.noise.actuator == 0 and not gusty:
        keys = np.zeros(len(rngs), np.int64)
    else:
        keys = np.array([rng.integers(0, 2**63 - 1) for rng in rngs], np.int64)
    return inputs._replace(noise=inputs.noise._replace(keys=keys))
