"""The range of every parameter of a GP run, checked whenever a :class:`gp.params.Params` is
made (so a preset, a parameter file, an option and ``--set`` are all checked alike).

Each message names the parameter, what it expects and what came:

>>> list(problems({"population": 1}))
['population: expected an integer from 2 to 1,000,000, got 1']
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

from gp.simulate_command import settings_problems, split_settings
from primitives import ROLE_TERMINALS, SETS
from primitives.individual import MAX_TREES

MAX_POPULATION = 1_000_000  # trees held in memory at once
MAX_EVALUATIONS = 1_000_000_000
MAX_SEED = 2**63 - 1
MAX_DEPTH = 100  # trees are walked recursively
MAX_SIZE = 1_000_000  # trials, vehicles, redraws, breed-ahead, workers: beyond is a mistake
MAX_VALIDATION_TRIALS = 10_000
MAX_WORKERS = 1024  # each worker runs two servers: more would only overload the machine
MAX_ISLANDS = 10_000
SELECTIONS = ("fitness", "nsga2")
# whom a coevolving child meets (gp.coevolution.opponents): the other population's current
# best (ECJ's elite) and opponent_k drawn at random, only the elite, or only the k at random
OPPONENT_SCHEMES = ("elite+random", "elite", "random")
REPLACEMENTS = ("uniform", "tournament-worst")
MAX_CHAMPIONS = 1000
PROBABILITIES = ("crossover_prob", "reproduction_prob", "mutation_prob")
SUM_TOLERANCE = 1e-9
# the objectives a simulate trial reports (gp.engine.objectives): +1 maximised, -1 minimised
OBJECTIVE_WEIGHTS = {
    "crashes": -1.0,
    "center_dist": -1.0,
    "target_dist": -1.0,
    "targets_reached": 1.0,
    "fuel": -1.0,
    "completion_time": -1.0,
    "unseen": -1.0,  # a recon mission's U
    "coverage": 1.0,  # a recon mission's share of cells seen
}
DEFAULT_OBJECTIVES = ("crashes", "center_dist", "target_dist", "targets_reached")
RECON_OBJECTIVES = ("unseen", "coverage")
FITNESS_TERMS = {"fuel": "fuel_weight", "completion_time": "time_weight"}  # simulate's settings


def problems(p: dict[str, Any]) -> Iterator[str]:
    """What is wrong with the parameters ``p`` (a Params' fields by name), first first."""
    yield from _integer(p, "population", 2, MAX_POPULATION)
    yield from _integer(p, "islands", 1, MAX_ISLANDS)
    total = p.get("population", 2) * p.get("islands", 1)
    if total > MAX_POPULATION:
        yield f"population × islands: expected at most {MAX_POPULATION:,} trees, got {total:,}"
    low_is = "population" if p.get("islands", 1) == 1 else "population × islands"
    yield from _integer(p, "evaluations", total, MAX_EVALUATIONS, low_is)
    yield from _integer(p, "seed", 0, MAX_SEED)
    yield from _integer(p, "trials", 1, MAX_SIZE)
    yield from _integer(p, "vehicles", 1, MAX_SIZE)
    yield from _positive(p, "time")
    if p.get("max_speed", 0) != 0:
        yield from _positive(p, "max_speed", " (or 0: the simulator's default)")
    yield from _integer(p, "max_depth", 1, MAX_DEPTH)
    yield from _integer(p, "init_min_depth", 2, p.get("max_depth", MAX_DEPTH))
    yield from _integer(p, "init_max_depth", p.get("init_min_depth", 2), p.get("max_depth", 1))
    yield from _integer(p, "mutation_depth", 1, p.get("max_depth", MAX_DEPTH))
    yield from _integer(p, "init_redraws", 0, MAX_SIZE)
    yield from _integer(p, "tournament_size", 1, MAX_SIZE)
    yield from _integer(p, "max_size", 0, MAX_SIZE)  # 0: no limit
    for name in (*PROBABILITIES, "internal_point_prob"):
        yield from _probability(p, name)
    yield from _operators_sum_to_one(p)
    if p.get("selection", "fitness") not in SELECTIONS:
        expected = " or ".join(map(repr, SELECTIONS))
        yield f"selection: expected {expected}, got {p['selection']!r}"
    yield from _search(p)
    yield from _coevolution(p)
    yield from _integer(p, "migration_interval", 1, MAX_EVALUATIONS)
    yield from _integer(p, "migrants", 0, p.get("population", 2))
    yield from _integer(p, "breed_ahead", 1, MAX_SIZE)
    yield from _positive(p, "worst_fitness", " (above any fitness a simulation gives)")
    yield from _integer(p, "validation_trials", 0, MAX_VALIDATION_TRIALS)
    yield from _integer(p, "champions", 1, MAX_CHAMPIONS)
    yield from _integer(p, "champion_trials", 1, MAX_VALIDATION_TRIALS)
    yield from _integer(p, "workers", 0, MAX_WORKERS)
    yield from _positive(p, "timeout")  # finite: a time-out of inf waits for ever
    if p.get("pipeline", "serve") not in ("serve", "process"):
        yield f"pipeline: expected 'serve' or 'process', got {p['pipeline']!r}"
    yield from settings_problems(p.get("simulate_settings", ""))
    yield from _roles(p)
    yield from _objectives(p)
    yield from _fitness_terms(p)


def _search(p: dict[str, Any]) -> Iterator[str]:
    """Replacement, program memory and clone retries (docs/model.md §9)."""
    replacement = p.get("replacement", "uniform")
    if replacement not in REPLACEMENTS:
        expected = " or ".join(map(repr, REPLACEMENTS))
        yield f"replacement: expected {expected}, got {replacement!r}"
    elif replacement != "uniform" and p.get("selection", "fitness") == "nsga2":
        yield (
            f"replacement: selection nsga2 removes the worst of the N + 1 itself: expected "
            f"'uniform' with it, got {replacement!r}"
        )
    yield from _integer(p, "replacement_size", 1, MAX_SIZE)
    yield from _integer(p, "memory_trials", 0, MAX_EVALUATIONS)
    if p.get("memory_trials", 0) and not p.get("program_memory", False):
        yield (
            f"memory_trials: counts the trials of program_memory: expected program_memory = "
            f"true with it, got memory_trials = {p['memory_trials']} without"
        )
    yield from _integer(p, "clone_retries", 0, MAX_SIZE)


def _coevolution(p: dict[str, Any]) -> Iterator[str]:
    """The opponents of gp coevolve (docs/model.md §9, Coevolution)."""
    scheme = p.get("opponents", OPPONENT_SCHEMES[0])
    if scheme not in OPPONENT_SCHEMES:
        expected = " or ".join(map(repr, OPPONENT_SCHEMES))
        yield f"opponents: expected {expected}, got {scheme!r}"
    low_k = 1 if scheme == "random" else 0  # at least one opponent
    k, population = p.get("opponent_k", low_k), p.get("population", 2)
    if not low_k <= k <= population:
        yield (
            f"opponent_k: expected an integer from {low_k} to the other population's size "
            f"({population}), got {k!r}"
        )
    yield from _integer(p, "hall_of_fame", 0, MAX_SIZE)


# the shipped presets (gp/presets) of gp coevolve, whose parameters coevolution_problems
# accepts, on a guard map; every other preset is a run of one swarm (gp evolve's, multirun's)
COEVOLUTION_PRESETS = ("coevo-quick",)


def coevolution_problems(p: dict[str, Any]) -> Iterator[str]:
    """What ``gp coevolve`` cannot run of parameters otherwise good (docs/model.md §9,
    Coevolution): two teams of one tree each, both populations founded, one child at a
    time, the fitness tournament. gp coevolve asks it before the general checks
    (:func:`problems`), whose bounds, a run of one swarm's, are lower."""
    roles, population = tuple(p.get("roles", ())), p.get("population", 2)
    if len(roles) != 2:
        shown = f"[{', '.join(map(str, roles))}]" if roles else "none"
        presets = " or ".join(f"--preset {name}" for name in COEVOLUTION_PRESETS)
        yield (
            "roles: a coevolution flies a guard map's two teams, raiders against guards: "
            f"expected two counts, raiders then guards (e.g. 10,10 on the map guard, as "
            f"{presets} has), got {shown}"
        )
    if p.get("trees", 1) != 1:
        yield f"trees: expected 1 (each team's member is one tree), got {p['trees']}"
    if p.get("evaluations", 0) < 2 * population:
        yield (
            f"evaluations: expected at least both initial populations (2 × {population} = "
            f"{2 * population}), got {p.get('evaluations')}"
        )
    expected = {"islands": 1, "selection": "fitness", "program_memory": False, "breed_ahead": 1}
    for name, value in expected.items():
        if p.get(name, value) != value:
            yield f"{name}: coevolution expects {value!r}, got {p[name]!r}"


def _objectives(p: dict[str, Any]) -> Iterator[str]:
    names = p.get("objectives", ())
    known = ", ".join(OBJECTIVE_WEIGHTS)
    unknown = [n for n in names if n not in OBJECTIVE_WEIGHTS]
    if unknown:
        yield f"objectives: expected names among {known}, got {unknown[0]!r}"
    elif names and (len(names) < 2 or len(set(names)) < len(names)):
        yield (
            f"objectives: expected two or more distinct names (or none: the default), got "
            f"{list(names)}"
        )


def fitness_terms(text: str) -> dict[str, float]:
    """``"fuel=0.01, completion_time=5"`` as simulate's settings and their weights
    ({"fuel_weight": 0.01, "time_weight": 5.0}); ValueError for anything else."""
    terms: dict[str, float] = {}
    for item in split_settings(text):
        name, equals, value = (part.strip() for part in item.partition("="))
        if name not in FITNESS_TERMS or not equals:
            expected = " or ".join(f"{n}=WEIGHT" for n in FITNESS_TERMS)
            raise ValueError(f"expected {expected}, got {item!r}")
        try:
            weight = float(value)
        except ValueError:
            raise ValueError(f"{name}: expected a weight (a number ≥ 0), got {value!r}") from None
        if not (math.isfinite(weight) and weight >= 0):
            raise ValueError(f"{name}: expected a weight (a number ≥ 0), got {value!r}")
        if FITNESS_TERMS[name] in terms:
            raise ValueError(f"{name}: expected it once, got it twice")
        terms[FITNESS_TERMS[name]] = weight
    return terms


def _fitness_terms(p: dict[str, Any]) -> Iterator[str]:
    try:
        fitness_terms(p.get("fitness_terms", ""))
    except ValueError as exc:
        yield f"fitness_terms: {exc}"
    for setting in split_settings(p.get("simulate_settings", "")):
        if setting.partition("=")[0].strip() in FITNESS_TERMS.values():
            yield (
                f"simulate_settings: {setting.partition('=')[0].strip()} is set by gp's "
                f'fitness_terms (e.g. fitness_terms = "fuel=0.01"): expected it there, '
                f"got {setting!r}"
            )


def _role_terminals(name: object) -> list[str]:
    if not isinstance(name, str) or name not in SETS:
        return []
    return [t for t in SETS[name].terminals if t in ROLE_TERMINALS]


def _roles(p: dict[str, Any]) -> Iterator[str]:
    """Trees and roles agree: one role per tree, the roles' counts the swarm's vehicles."""
    yield from _integer(p, "trees", 1, MAX_TREES)
    trees, roles, vehicles = p.get("trees", 1), p.get("roles", ()), p.get("vehicles", 1)
    shown = ", ".join(map(str, roles))
    for setting in split_settings(p.get("simulate_settings", "")):
        if setting.partition("=")[0].strip() == "roles":
            yield (
                "simulate_settings: roles is gp's own (it passes --set roles=… to every "
                f"simulate): expected it as the parameter roles, got {setting!r}"
            )
    if not roles and _role_terminals(p.get("primitive_set", "T0")):
        yield (
            f"primitive_set {p['primitive_set']}: its {_role_terminals(p['primitive_set'])[0]} "
            "senses a swarm of roles: expected roles (e.g. --set roles=15,5), got none"
        )
    if any(k < 1 for k in roles):
        yield f"roles: expected vehicle counts ≥ 1, one per tree, got [{shown}]"
    elif roles and sum(roles) != vehicles:
        yield (
            f"roles: expected counts that sum to vehicles = {vehicles}, got [{shown}] "
            f"(sum {sum(roles)})"
        )
    elif isinstance(trees, int) and trees > 1 and len(roles) != trees:
        got = f"[{shown}]" if roles else "none"
        yield f"roles: expected {trees} counts (trees = {trees}: one role per tree), got {got}"


def _integer(p: dict[str, Any], name: str, low: int, high: int, low_is: str = "") -> Iterator[str]:
    value = p.get(name)
    if value is not None and not low <= value <= high:
        bound = f"the {low_is} ({low:,})" if low_is else f"{low:,}"
        yield f"{name}: expected an integer from {bound} to {high:,}, got {value!r}"


def _positive(p: dict[str, Any], name: str, note: str = "") -> Iterator[str]:
    value = p.get(name)
    if value is not None and not (math.isfinite(value) and value > 0):
        yield f"{name}: expected a finite number > 0{note}, got {value!r}"


def _probability(p: dict[str, Any], name: str) -> Iterator[str]:
    value = p.get(name)
    if value is not None and not 0 <= value <= 1:
        yield f"{name}: expected a probability from 0 to 1, got {value!r}"


def _operators_sum_to_one(p: dict[str, Any]) -> Iterator[str]:
    if any(p.get(name) is None for name in PROBABILITIES):
        return
    values: list[float] = [p[name] for name in PROBABILITIES]
    if abs(sum(values) - 1) > SUM_TOLERANCE:
        terms = " + ".join(f"{v:g}" for v in values)
        yield (
            f"{' + '.join(PROBABILITIES)}: expected a sum of 1 (they are not rescaled), got "
            f"{terms} = {sum(values):g}"
        )
