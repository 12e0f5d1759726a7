"""The configurations ``gp compare`` flies: from a configurations file or ``--config`` options.

A configuration is a map, a swarm size and a simulation time. What normalisation needs of
the map (its default time, its number of targets |G| and its path length L) comes from
simulate itself (``simulate --describe --map MAP``), so gp never reads a map file.

In a configurations file a ``map`` is a shipped map's name (a plain word: ``baseline``) or
the path of a map file, relative to the configurations file's folder; a configuration may
also set any other simulator parameter for every controller it flies, as a run's
``simulate_settings`` does (``simulate_settings = "sensor_noise=0.05, actuator_noise=0.05"``).

A guard map flies two teams (roles), which a configuration need not set: its controllers
bring them (a coevolution run its params.toml's). A map that simulate will not describe
without roles is described with ``teams``, the roles of the comparison's controllers
(``roles=10,10``); each controller's own flight is checked by :func:`check_flights`.
"""

from __future__ import annotations

import json
import math
import subprocess
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeGuard

from gp.errors import GPError
from gp.evaluation.programs import program_path
from gp.experiments.compare import CHUNK_TRIALS, Configuration, Contender
from gp.simulate_command import describe_args, is_map_name, settings_problems, split_settings
from primitives.config_files import field_error, load_toml, reject_unknown
from primitives.workers import worker_count

PRESETS = Path(__file__).parent / "presets"  # configurations files, not gp evolve presets
SHIPPED = {"thesis": PRESETS / "thesis.toml"}
DEFAULT_TRIALS = 100
DEFAULT_SEED = 0  # seeds 0 .. 99: the simulator README's hand-coded table uses the same
DEFAULT_VEHICLES = 20
MAX_TRIALS = 1_000_000  # per controller and configuration: more is a typo, not a study
_FILE_KEYS = ("configuration", "max_speed", "seed", "trials")
_CONFIG_KEYS = ("map", "name", "simulate_settings", "time", "vehicles")
_GIVEN_AS = {  # where a comparison takes what simulate_settings may not set
    "vehicles": "the configuration's vehicles",
    "time": "the configuration's time",
    "max_speed": "[max_speed] or --max-speed",
}


@dataclass(frozen=True)
class Setup:
    """Configurations with the defaults a configurations file gives."""

    configurations: tuple[Configuration, ...]
    trials: int = DEFAULT_TRIALS
    seed: int = DEFAULT_SEED
    max_speed: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class MapFacts:
    """What simulate says of a map: its default time, |G|, L and its mission's kind."""

    time: float
    targets: int
    path_length: float
    mission: str = "targets"


def load_configurations(name_or_path: str, teams: tuple[str, ...] = ()) -> Setup:
    """A shipped configurations file by name (``thesis``) or one by path (``teams``: the
    settings to describe a map that needs teams with, the module's docstring says)."""
    path = SHIPPED.get(name_or_path, Path(name_or_path))
    if not path.is_file():
        raise GPError(
            f"configurations {name_or_path!r}: expected {', '.join(SHIPPED)} or the path of "
            "a TOML file; there is no such file"
        )
    return _setup(load_toml(path, "configurations file", GPError), path, teams)


def _setup(data: dict, path: Path, teams: tuple[str, ...]) -> Setup:
    where = f"configurations file {path}"
    reject_unknown(data, _FILE_KEYS, where, GPError)
    tables = data.get("configuration")
    if not isinstance(tables, list) or not tables:
        raise GPError(f"{where}: expected one or more [[configuration]] tables")
    facts: dict[str, MapFacts] = {}
    configurations = [
        _configuration(t, f"{where}: configuration {i + 1}", path.parent, facts, teams)
        for i, t in enumerate(tables)
    ]
    speeds = data.get("max_speed", {})
    if not isinstance(speeds, dict) or not all(_positive(v) for v in speeds.values()):
        raise GPError(
            f"{where}: [max_speed]: expected CONTROLLER = a finite speed > 0, got {speeds!r}"
        )
    trials, seed = data.get("trials", DEFAULT_TRIALS), data.get("seed", DEFAULT_SEED)
    if not (_integer(trials) and 2 <= trials <= MAX_TRIALS and _integer(seed) and seed >= 0):
        raise GPError(
            f"{where}: expected trials from 2 to {MAX_TRIALS:,} and seed >= 0, got {trials!r} "
            f"and {seed!r}"
        )
    return Setup(_unique(configurations), trials, seed, {k: float(v) for k, v in speeds.items()})


def _configuration(
    table: object, where: str, base: Path, facts: dict, teams: tuple[str, ...]
) -> Configuration:
    if not isinstance(table, dict):
        raise GPError(f"{where}: expected a table, got {table!r}")
    reject_unknown(table, _CONFIG_KEYS, where, GPError)
    map_name = table.get("map")
    if not isinstance(map_name, str) or not map_name:
        raise field_error(where, "map", "a map name or path", map_name, GPError)
    if not is_map_name(map_name) and not Path(map_name).is_absolute():
        map_name = str(base / map_name)  # a map file beside the configurations file
    vehicles = table.get("vehicles", DEFAULT_VEHICLES)
    settings = table.get("simulate_settings", "")
    if not isinstance(settings, str):
        raise field_error(where, "simulate_settings", '"NAME=VALUE, ..."', settings, GPError)
    for problem in settings_problems(settings, _GIVEN_AS):
        raise GPError(f"{where}: {problem}")
    return configuration(
        map_name, vehicles, table.get("time"), table.get("name"), where, facts,
        split_settings(settings), teams,
    )  # fmt: skip


def configuration(
    map_name: str,
    vehicles: object,
    time: object,
    name: object,
    where: str,
    facts: dict[str, MapFacts] | None = None,
    settings: tuple[str, ...] = (),
    teams: tuple[str, ...] = (),
) -> Configuration:
    """A configuration, completed from simulate's description of its map (``facts`` caches
    the descriptions by map); ``settings`` are simulate's ``--set NAME=VALUE`` for it, and
    ``teams`` the settings to describe it with if simulate refuses it without (a guard map
    without roles): its controllers bring them."""
    if not _integer(vehicles) or vehicles < 1:
        raise field_error(where, "vehicles", "an integer >= 1", vehicles, GPError)
    if time is not None and not _positive(time):
        raise field_error(where, "time", "a number > 0", time, GPError)
    seconds = float(time) if time is not None else None
    name = name if name is not None else f"{Path(map_name).stem}-{vehicles}"
    if not isinstance(name, str) or not name:
        raise field_error(where, "name", "a non-empty string", name, GPError)
    facts = {} if facts is None else facts
    key = f"{map_name}:{vehicles}:{seconds}:{settings}"  # simulate checks the whole flight
    if key not in facts:
        facts[key] = _described(map_name, where, vehicles, seconds, settings, teams)
    known = facts[key]
    if not known.path_length > 0:
        raise GPError(
            f"{where}: map {map_name} has path length {known.path_length:g}: the normalised "
            "fitness divides by it; expected targets away from the start"
        )
    seconds = known.time if seconds is None else seconds
    return Configuration(
        name, map_name, vehicles, seconds, known.targets, known.path_length, settings,
        known.mission,
    )  # fmt: skip


def _described(
    map_name: str,
    where: str,
    vehicles: int,
    seconds: float | None,
    settings: tuple[str, ...],
    teams: tuple[str, ...],
) -> MapFacts:
    """The map's facts as described with ``settings``, else (refused) with ``teams`` too;
    the first refusal when both are refused."""
    try:
        return describe_map(map_name, where, vehicles, seconds, settings)
    except GPError as refused:
        if not teams:
            raise
        try:
            return describe_map(map_name, where, vehicles, seconds, settings + teams)
        except GPError:
            raise refused from None


def parse_inline(specs: tuple[str, ...], teams: tuple[str, ...] = ()) -> Setup:
    """Configurations from ``--config MAP[:VEHICLES[:TIME]]`` options (``teams``: as
    :func:`load_configurations`)."""
    configurations: list[Configuration] = []
    facts: dict[str, MapFacts] = {}
    for spec in specs:
        parts = spec.split(":")
        try:
            vehicles = int(parts[1]) if len(parts) > 1 else DEFAULT_VEHICLES
            time = float(parts[2]) if len(parts) > 2 else None
        except ValueError:
            parts = []
        if not parts or len(parts) > 3 or not parts[0]:
            raise GPError(f"--config: expected MAP[:VEHICLES[:TIME]], got {spec!r}")
        name = spec.replace(":", "-") if len(parts) > 1 else f"{Path(parts[0]).stem}-20"
        where = f"--config {spec}"
        configurations.append(
            configuration(parts[0], vehicles, time, name, where, facts, (), teams)
        )
    return Setup(_unique(configurations))


def check_flights(
    contenders: tuple[Contender, ...], configurations: tuple[Configuration, ...]
) -> None:
    """Every configuration as each controller flies it, checked by ``simulate --describe``
    before anything flies or is written: a controller's roles or max speed that simulate
    refuses there (roles that do not sum to its vehicles) stopped the comparison mid-run.
    A configuration flown as described when it was made is not asked again; the rest are
    asked at once, each a process of its own."""
    flights = {
        (cfg.map, cfg.vehicles, cfg.time, cfg.settings + ctl.settings, ctl.max_speed): (
            f"controller {ctl.label} on {cfg.name}"
        )
        for cfg in configurations
        for ctl in contenders
        if ctl.settings or ctl.max_speed is not None
    }
    with ThreadPoolExecutor(max_workers=worker_count()) as pool:
        done = [pool.submit(describe_map, m, where, n, t, s, v)
                for (m, n, t, s, v), where in flights.items()]  # fmt: skip
    for future in done:
        future.result()  # the first refusal, in the order of the configurations


def describe_map(
    map_name: str,
    where: str,
    vehicles: int | None = None,
    time: float | None = None,
    settings: tuple[str, ...] = (),
    max_speed: float | None = None,
) -> MapFacts:
    """The map's time, |G| and L as ``simulate --describe`` gives them; GPError with
    simulate's own message if it refuses the map, the settings or a chunk's flight (at
    ``max_speed``: None, simulate's default)."""
    flight = describe_args(map_name, vehicles, time, CHUNK_TRIALS, settings, max_speed)
    command = [program_path("simulate"), *flight]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        message = done.stderr.strip().removeprefix("Error: ") or f"exit {done.returncode}"
        raise GPError(f"{where}: {message}")
    try:
        described = json.loads(done.stdout)["map"]
        return MapFacts(
            float(described["time"]), len(described["targets"]),
            float(described["path_length"]), str(described.get("mission", "targets")),
        )  # fmt: skip
    except (ValueError, KeyError, TypeError) as exc:
        raise GPError(f"{where}: simulate --describe gave unexpected JSON: {exc!r}") from None


def _unique(configurations: list[Configuration]) -> tuple[Configuration, ...]:
    names = [c.name for c in configurations]
    if len(set(names)) < len(names):
        raise GPError(f"configuration names must differ, got {', '.join(names)}")
    return tuple(configurations)


def _integer(value: object) -> TypeGuard[int]:
    return isinstance(value, int) and not isinstance(value, bool)


def _positive(value: object) -> TypeGuard[int | float]:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return math.isfinite(value) and value > 0
