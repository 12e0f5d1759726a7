"""Before a run starts: simulate itself judges the simulation every evaluation will ask for.

``simulate --describe`` with an evaluation's arguments checks the map, every simulation
parameter, the number of steps and the memory the flight needs, and flies nothing. A run
that simulate would refuse is refused at once with simulate's own message, instead of
failing every one of its evaluations.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from gp.errors import GPError
from gp.evaluation.individual import evaluation_args
from gp.evaluation.programs import Answer, ProcessPool
from gp.params import Params
from gp.params_check import RECON_OBJECTIVES
from primitives import SETS, ungiven_terminals

DESCRIBE_SECONDS = 120.0  # simulate starts (imports numpy and its kernels) and answers
BREVE_STEP = 0.05  # the step simulate weighs its sums and its crash penalty by (docs/model.md §7)


def check_simulation(params: Params, coevolution: bool = False) -> dict[str, Any]:
    """simulate's description of the run's simulations (:func:`describe`); GPError with
    simulate's message if it refuses them, or where the map's teams do not fit the run: a
    guard mission's two teams evolve against each other (``coevolution``), never as one
    swarm."""
    answer = _describe(params)
    if not answer.ok:
        message = answer.stderr.strip().removeprefix("Error: ") or f"exit {answer.exit}"
        raise GPError(f"simulate refuses the run's simulations: {message}")
    described = _described(answer.stdout)
    _check_mission(params, described)
    _check_teams(params, described, coevolution)
    bound = fitness_bound(described) if described else None
    if bound is not None and not params.worst_fitness > bound:
        raise GPError(
            f"worst_fitness {params.worst_fitness:g}: expected a fitness above any that this "
            f"run's simulations can give (at most {bound:.4g}), so that a failed evaluation "
            "never beats a flown one"
        )
    return described


def _check_teams(params: Params, described: dict[str, Any], coevolution: bool) -> None:
    mission = described.get("map", {}).get("mission", "targets")
    if coevolution and mission != "guard":
        raise GPError(
            f"map {params.map}: coevolution flies raiders against guards: expected a map of "
            f'[mission] kind = "guard" (e.g. --map guard), got one of {mission}'
        )
    if not coevolution and mission == "guard":
        raise GPError(
            f"map {params.map}: a guard mission's raiders and guards evolve against each "
            "other: expected gp coevolve (e.g. gp coevolve --preset coevo-quick), got a "
            "run of one swarm, which the raiders' fitness alone would judge"
        )


def describe(params: Params) -> dict[str, Any]:
    """``simulate --describe`` of an evaluation of the run: the map and every simulation
    parameter as simulate will fly them (its defaults filled in), or {} if it refuses."""
    answer = _describe(params)
    return _described(answer.stdout) if answer.ok else {}


def kernels_cached(described: dict[str, Any]) -> bool:
    """Whether simulate's kernels are compiled (in numba's cache), by its description;
    True where it did not say (a refused description: the evaluations say why)."""
    return bool(described.get("kernels_compiled", True))


def _describe(params: Params) -> Answer:
    described_flight = evaluation_args(None, params, params.seed, out=None)
    return ProcessPool("simulate", 1, DESCRIBE_SECONDS).run(described_flight)


def _terms_bound(config: dict[str, Any], vehicles: int, end: float) -> float:
    """The optional fitness terms at most: fuel ≤ n · steps · the largest velocity change
    of a step (2 · max_speed; a point mass's max_thrust / mass · dt), time ≤ T."""
    steps = round(end / float(config["dt"]))
    change = 2 * float(config["max_speed"])
    if config.get("dynamics") == "point-mass":
        change = float(config["max_thrust"]) / float(config["mass"]) * float(config["dt"])
    fuel = vehicles * steps * change * float(config.get("fuel_weight", 0.0))
    return fuel + end * float(config.get("time_weight", 0.0))


def _check_mission(params: Params, described: dict[str, Any]) -> None:
    """GPError where the run's terminals or objectives ask what its map's mission cannot
    give: every program would fail, or every report lack the objective (docs/model.md §4)."""
    world = described.get("map")
    if not isinstance(world, dict):
        return
    kind = world.get("mission", "targets")
    recon = kind == "recon"
    senses = [t for t in SETS[params.primitive_set].terminals if t in ungiven_terminals(kind)]
    if senses:
        instead = "recon" if recon else "T0 (or another of targets)"
        raise GPError(
            f"primitive_set {params.primitive_set}: its {senses[0]} is not given by the "
            f"{kind} mission of map {world.get('name')}: expected primitive_set {instead}"
        )
    only_recon = [o for o in params.objective_names if o in RECON_OBJECTIVES]
    if only_recon and not recon:
        raise GPError(
            f"objectives: {only_recon[0]} is a recon mission's, and map {world.get('name')} "
            f"is of {kind}: expected objectives it reports (e.g. crashes, fuel, "
            "completion_time)"
        )


def _described(text: str) -> dict[str, Any]:
    """simulate --describe's object, or {} if the answer is not one (say nothing of it)."""
    try:
        described = json.loads(text)
    except ValueError:
        return {}
    return described if isinstance(described, dict) else {}


def fitness_bound(described: dict[str, Any]) -> float | None:
    """An upper bound of any trial's fitness F (and of its C and D) in the described
    simulation (docs/model.md §7): F ≤ C + D + CP, every vehicle within the start cube
    plus max_speed · T of the start, so within that reach of each other and of the
    start's farthest target (a moving one's farthest, ``target_reach``); CP at most every
    vehicle lost at t = 0; a mission's term (tracking's A, recon's U) at most
    mission_weight · β · L · n a step; the fitness
    terms at most their weights times every vehicle's largest velocity change each step
    (or a point mass's thrust) and T. Under equation 31 (``fitness = "eq31"``)
    F ≤ (C + D) · (n + 1). None if the description lacks a field.

    >>> described = {"map": {"start": [0, 0, 0], "targets": [[3, 4, 0]], "path_length": 5},
    ...     "config": {"time": 1.0, "dt": 0.5, "max_speed": 1.0, "vehicles": 2, "beta": 0.1,
    ...     "start_side": 2.0}}
    >>> round(fitness_bound(described), 1)  # 20 · ((5 + r) + 2r) + 2 · 10, r = √3 + 1
    283.9
    """
    try:
        world, config = described["map"], described["config"]
        start, targets = np.array(world["start"], float), np.array(world["targets"], float)
        end, dt = float(config["time"]), float(config["dt"])
        reach = math.sqrt(3) * float(config["start_side"]) / 2 + float(config["max_speed"]) * end
        weight = round(end / dt) * dt / BREVE_STEP  # the steps' weights, summed
        far = float(np.linalg.norm(targets - start, axis=1).max()) if len(targets) else 0.0
        target = max(far, float(world.get("target_reach", 0.0))) + reach
        vehicles = int(config["vehicles"])
        worth = float(config["beta"]) * float(world["path_length"])  # CP's a lost vehicle a step
        # tracking's A (beside D) or recon's U (in its place): at most n vehicle-equivalents
        target += float(world.get("mission_weight", 0.0)) * worth * vehicles
        lost = worth * end / BREVE_STEP
        terms = _terms_bound(config, vehicles, end)
        if config.get("fitness", "eq25") == "eq31":
            return weight * (target + 2 * reach) * (vehicles + 1) + terms
        return weight * (target + 2 * reach) + lost * vehicles + terms
    except (KeyError, TypeError, ValueError):
        return None
