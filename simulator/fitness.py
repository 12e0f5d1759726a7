"""The objectives of docs/model.md §7 for each trial, from the tally the step kernel accumulates.

C = Σ steps w · mean‖p_i − centre‖, D = Σ steps w · mean‖p_i − target_i‖ (w = dt / 0.05),
CP = β · L · Σ crashed (T − t_crash) / 0.05, R = (vehicle, target) pairs reached, and
F = (C + D + CP) · (n·|G| − R) / (n·|G| + 1) (equations 25–26, ``fitness = "eq25"``;
without the factor on a mission, with tracking's A added and recon's U for D, each
pricing a vehicle-equivalent not doing the mission as CP prices a lost one; plus the optional terms
fuel_weight · fuel + time_weight · completion_time), or
the initial tests' equation 31 (``"eq31"``): F = (C + D) · (n·|G| − R) / (n·|G| + 1) ·
(crashes + 1), a crash counted whenever it happens. The crash penalty CP is reported under
both.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from simulator.config import SimConfig
from simulator.guard_map import TEAMS
from simulator.inputs import BREVE_STEP, MISSIONS, Scoring, State, Tally  # crash_cause: CAUSES
from simulator.maps import WorldMap
from simulator.team_fitness import team_records


@dataclass(frozen=True)
class TrialResult:
    seed: int
    fitness: float
    targets_reached: int
    crashes: int
    center_dist: float
    target_dist: float
    crash_penalty: float
    crashes_ground: int
    crashes_obstacle: int
    crashes_vehicle: int
    mean_crash_time: float | None  # None: no vehicle crashed
    fuel: float = 0.0  # Σ ‖a‖·dt over the vehicles and steps
    completion_time: float = 0.0  # when the mission was done, else T
    # tracking: each vehicle's share of the steps it ended within the target radius
    within_target: list[float] | None = None
    unseen: float | None = None  # recon: U, the unseen term that takes D's place
    away: float | None = None  # tracking: A, the live vehicles' time off the target, priced
    coverage: float | None = None  # recon: the share of cells seen at the end
    coverage_curve: list[float] | None = None  # recon: the share seen after each second

    def to_dict(self) -> dict:
        """The record; a mission's own measures only on that mission."""
        values = asdict(self)
        return {k: v for k, v in values.items() if v is not None or k in _ALWAYS}


_ALWAYS = ("mean_crash_time",)  # None there is a value (no crash)


@dataclass(frozen=True)
class GuardTrialResult(TrialResult):
    """A guard mission's trial (its own class: a record of one swarm keeps its fields as
    they were pinned): its fitness and parts the raiders', and each team's."""

    strikes: int = 0  # raiders that reached a target
    interceptions: int = 0  # raiders a guard intercepted
    teams: list[dict] = field(default_factory=list)  # each team's record (team_fitness)
    # each vehicle's end, for pictures: "struck", "intercepted", "crashed" or "flying" (to
    # the trial's end: a retired guard flew to it)
    fates: list[str] = field(default_factory=list)


def fitness_value(
    c: float,
    d: float,
    cp: float,
    reached: int,
    n: int,
    n_targets: int,
    crashes: int = 0,
    rule: str = "eq25",
    mission: str = "targets",
) -> float:
    """F of one trial by ``rule`` (SimConfig.fitness): equation 25 or equation 31. On a
    tracking or recon mission (``d``: D + tracking's A, or recon's U) the factor of targets
    reached is left out: a moving target reached once is not tracked, and recon has no
    targets."""
    pairs = n * n_targets
    if mission != "targets":
        return (c + d) * (crashes + 1) if rule == "eq31" else c + d + cp
    if rule == "eq31":
        return (c + d) * (pairs - reached) / (pairs + 1) * (crashes + 1)
    return (c + d + cp) * (pairs - reached) / (pairs + 1)


def new_tally(shape: tuple[int, int], scoring: Scoring | None = None, steps: int = 0) -> Tally:
    """A tally of zeros for (trials, vehicles); a recon mission's (``scoring``) records
    its coverage after each of the ``steps`` steps."""
    k = shape[0]
    recon = scoring is not None and scoring.mission == MISSIONS.index("recon")
    guard = scoring is not None and scoring.mission == MISSIONS.index("guard")
    teams, fates = (len(TEAMS), shape[1]) if guard else (0, 0)
    return Tally(
        np.zeros(k),
        np.zeros(k),
        np.full(shape, np.nan),
        np.zeros(shape, np.int64),
        np.zeros(shape, np.int64),
        np.zeros(shape, np.int64),
        np.zeros(k),
        np.full(k, np.nan),
        np.zeros(k),
        np.zeros(k, np.int64),
        np.zeros((k, steps if recon else 0)),
        np.zeros((k, teams)),
        np.zeros((k, teams)),
        np.zeros((k, fates), np.int64),
        np.full((k, fates), np.nan),
    )


def results(
    tally: Tally, state: State, seeds: list[int], world: WorldMap, config: SimConfig, end: float
) -> list[TrialResult]:
    n_targets = len(world.targets)
    lost = np.nan_to_num(end - tally.crash_time, nan=0.0).sum(axis=1) / BREVE_STEP
    penalty = config.beta * world.path_length * lost
    return [
        _trial(k, seed, tally, penalty[k], n_targets, world, config, end)
        for k, seed in enumerate(seeds)
    ]


def _trial(
    k: int,
    seed: int,
    tally: Tally,
    penalty: float,
    n_targets: int,
    world: WorldMap,
    config: SimConfig,
    end: float,
) -> TrialResult:
    n, kind = tally.hits.shape[1], world.mission.kind
    reached = int(tally.hits[k].sum())
    c, d, cp = float(tally.center[k]), float(tally.target[k]), float(penalty)
    u = float(tally.mission[k]) if kind == "recon" else None
    a = float(tally.mission[k]) if kind == "tracking" else None
    times = tally.crash_time[k][np.isfinite(tally.crash_time[k])]
    ground, obstacle, vehicle = (int((tally.crash_cause[k] == 1 + i).sum()) for i in range(3))
    done = float(tally.done[k]) if np.isfinite(tally.done[k]) else end
    fuel = float(tally.fuel[k])
    rule = config.fitness
    goal = u if u is not None else d + (a or 0.0)  # the mission term with D, or in its place
    f = fitness_value(c, goal, cp, reached, n, n_targets, len(times), rule, kind)
    f += config.fuel_weight * fuel + config.time_weight * done
    steps = round(end / config.dt)
    guard = kind == "guard"
    teams = team_records(tally, k, config.vehicle_roles(), world, config, end) if guard else None
    if teams is not None:  # the record's own fitness and parts are the raiders' (team 0's)
        raiders = teams[0]
        f, c, d = raiders["fitness"], raiders["center_dist"], raiders["target_dist"]
        cp, reached = raiders["crash_penalty"], raiders["scored"]
    record = TrialResult(
        seed=seed,
        fitness=f,
        targets_reached=reached,
        crashes=len(times),
        center_dist=c,
        target_dist=d,
        crash_penalty=cp,
        crashes_ground=ground,
        crashes_obstacle=obstacle,
        crashes_vehicle=vehicle,
        mean_crash_time=float(times.mean()) if len(times) else None,
        fuel=fuel,
        completion_time=done,
        within_target=(tally.within[k] / steps).tolist() if kind == "tracking" else None,
        unseen=u,
        away=a,
        coverage=_coverage(tally, k) if kind == "recon" else None,
        coverage_curve=_curve(tally.coverage[k], config.dt) if kind == "recon" else None,
    )
    if teams is None:
        return record
    scored = {"strikes": teams[0]["scored"], "interceptions": teams[1]["scored"]}
    return GuardTrialResult(**asdict(record), **scored, teams=teams, fates=fates_of(tally, k))


def fates_of(tally: Tally, k: int) -> list[str]:
    """Each vehicle's end on a guard mission (Tally.fate: 1 struck, 2 intercepted)."""
    ends = {1: "struck", 2: "intercepted"}
    return [
        ends.get(int(fate), "crashed" if np.isfinite(crashed) else "flying")
        for fate, crashed in zip(tally.fate[k], tally.crash_time[k], strict=True)
    ]


def _coverage(tally: Tally, k: int) -> float:
    return float(tally.coverage[k, -1]) if tally.coverage.shape[1] else 0.0


def _curve(coverage: np.ndarray, dt: float) -> list[float]:
    """The share of cells seen after each whole time unit (1 s) of the flight."""
    every = max(1, round(1.0 / dt))
    return coverage[every - 1 :: every].tolist()
