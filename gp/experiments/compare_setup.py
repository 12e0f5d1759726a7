"""What ``gp compare`` is asked to fly: controllers resolved to modules, configurations loaded.

A controller is named by an s-expression file (converted by the real ``convert`` program),
a controller module (``.py``), a run directory (its ``best.py``, else ``best.sexpr``) or
``handcoded`` (the simulator's SPEC §7 controller). Every module flown is kept in the
output's ``controllers/`` directory as ``LABEL.py``, so a report holds what it judged.
"""

from __future__ import annotations

import shutil
import subprocess
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from gp.errors import GPError
from gp.experiments.compare import Configuration, Controller
from gp.pool import program_path

PRESETS = Path(__file__).parent / "presets"  # configurations files, not gp evolve presets
SHIPPED = {"thesis": PRESETS / "thesis.toml"}
DEFAULT_TRIALS = 100
DEFAULT_SEED = 0  # seeds 0 .. 99: the simulator README's hand-coded table uses the same
HANDCODED = "handcoded"
_FILE_KEYS = {"trials", "seed", "max_speed", "configuration"}
_CONFIG_KEYS = {"name", "map", "vehicles", "time"}


@dataclass(frozen=True)
class Setup:
    """Configurations with the defaults a configurations file gives."""

    configurations: tuple[Configuration, ...]
    trials: int = DEFAULT_TRIALS
    seed: int = DEFAULT_SEED
    max_speed: dict[str, float] = field(default_factory=dict)


def load_configurations(name_or_path: str) -> Setup:
    """A shipped configurations file by name (``thesis``) or one by path."""
    path = SHIPPED.get(name_or_path, Path(name_or_path))
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        known = ", ".join(SHIPPED)
        raise GPError(
            f"configurations {name_or_path!r}: expected {known} or a TOML file; {exc.strerror}"
        ) from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise GPError(f"configurations file {path}: not valid TOML: {exc}") from None
    return _setup(data, path)


def _setup(data: dict, path: Path) -> Setup:
    where = f"configurations file {path}"
    _no_unknown(data, _FILE_KEYS, where)
    tables = data.get("configuration")
    if not isinstance(tables, list) or not tables:
        raise GPError(f"{where}: expected one or more [[configuration]] tables")
    configurations = [
        _configuration(t, f"{where}: configuration {i + 1}", path.parent)
        for i, t in enumerate(tables)
    ]
    speeds = data.get("max_speed", {})
    if not isinstance(speeds, dict) or not all(_positive(v) for v in speeds.values()):
        raise GPError(f"{where}: [max_speed]: expected LABEL = speed > 0, got {speeds!r}")
    trials, seed = data.get("trials", DEFAULT_TRIALS), data.get("seed", DEFAULT_SEED)
    if not (_integer(trials) and trials >= 2 and _integer(seed) and seed >= 0):
        raise GPError(f"{where}: expected trials >= 2 and seed >= 0, got {trials!r} and {seed!r}")
    return Setup(_unique(configurations), trials, seed, {k: float(v) for k, v in speeds.items()})


def _configuration(table: object, where: str, base: Path) -> Configuration:
    if not isinstance(table, dict):
        raise GPError(f"{where}: expected a table, got {table!r}")
    _no_unknown(table, _CONFIG_KEYS, where)
    map_name = table.get("map")
    if not isinstance(map_name, str):
        raise GPError(f"{where}: field 'map': expected a map name or path, got {map_name!r}")
    if not _shipped_map(map_name) and not Path(map_name).is_absolute():
        map_name = str(base / map_name)  # a map file beside the configurations file
    return configuration(
        map_name, table.get("vehicles", 20), table.get("time"), table.get("name"), where
    )


def configuration(
    map_name: str, vehicles: object, time: object, name: object, where: str
) -> Configuration:
    """A configuration, completed from its map: default time, |G| and path length L."""
    if not (_integer(vehicles) and vehicles >= 1):
        raise GPError(f"{where}: field 'vehicles': expected an integer >= 1, got {vehicles!r}")
    if time is not None and not _positive(time):
        raise GPError(f"{where}: field 'time': expected a number > 0, got {time!r}")
    world = _load_map(map_name, where)
    name = name if name is not None else f"{Path(map_name).stem}-{vehicles}"
    if not isinstance(name, str) or not name:
        raise GPError(f"{where}: field 'name': expected a non-empty string, got {name!r}")
    return Configuration(
        name, map_name, vehicles, float(time or world.time), len(world.targets), world.path_length
    )


def parse_inline(specs: tuple[str, ...]) -> Setup:
    """Configurations from ``--config MAP[:VEHICLES[:TIME]]`` options."""
    configurations = []
    for spec in specs:
        parts = spec.split(":")
        try:
            vehicles = int(parts[1]) if len(parts) > 1 else 20
            time = float(parts[2]) if len(parts) > 2 else None
        except ValueError:
            parts = []
        if not parts or len(parts) > 3:
            raise GPError(f"--config: expected MAP[:VEHICLES[:TIME]], got {spec!r}")
        name = spec.replace(":", "-") if len(parts) > 1 else f"{Path(parts[0]).stem}-20"
        configurations.append(configuration(parts[0], vehicles, time, name, f"--config {spec}"))
    return Setup(_unique(configurations))


def _load_map(map_name: str, where: str):
    from simulator.errors import SimulationError
    from simulator.maps import load_map

    try:
        return load_map(map_name)
    except SimulationError as exc:
        raise GPError(f"{where}: {exc}") from None


def _shipped_map(name: str) -> bool:
    from simulator.maps import MAP_NAMES

    return name in MAP_NAMES


def resolve_controllers(
    specs: tuple[str, ...], labels: tuple[str, ...], workdir: Path, speeds: dict[str, float]
) -> tuple[Controller, ...]:
    """Each named controller as a module simulate can fly, labelled, with its max speed."""
    if len(labels) > len(specs):
        raise GPError(f"--label: {len(labels)} labels for {len(specs)} controllers")
    names = [*labels, *(_default_label(s) for s in specs[len(labels) :])]
    for label in names:
        if not label or "/" in label or label.startswith("."):
            raise GPError(f"controller label {label!r}: expected a plain name")
    if len(set(names)) < len(names):
        raise GPError(f"controller labels must differ, got {', '.join(names)}; give --label")
    workdir.mkdir(parents=True, exist_ok=True)
    return tuple(
        Controller(label, _module(spec, workdir / f"{label}.py"), spec, speeds.get(label))
        for spec, label in zip(specs, names, strict=True)
    )


def _default_label(spec: str) -> str:
    path = Path(spec)
    return path.name if path.is_dir() else path.stem


def _module(spec: str, module: Path) -> str:
    """What simulate flies: ``handcoded``, or ``spec`` copied or converted to ``module``."""
    path = Path(spec)
    if spec == HANDCODED and not path.exists():
        return HANDCODED
    if path.is_dir():
        path = next((p for p in (path / "best.py", path / "best.sexpr") if p.is_file()), None)
        if path is None:
            raise GPError(
                f"controller {spec}: a run directory needs best.py or best.sexpr; neither is there"
            )
    if not path.is_file():
        raise GPError(
            f"controller {spec}: no such file or directory; expected an s-expression file, "
            f"a controller module (.py), a run directory or {HANDCODED!r}"
        )
    if path.suffix == ".py":
        shutil.copyfile(path, module)
    else:
        _convert(path, module)
    return str(module)


def _convert(source: Path, module: Path) -> None:
    done = subprocess.run(
        [program_path("convert"), str(source), "-o", str(module)], capture_output=True, text=True
    )
    if done.returncode != 0:
        message = done.stderr.strip().removeprefix("Error: ")
        raise GPError(f"controller {source}: convert failed: {message}")


def _no_unknown(table: dict, known: set[str], where: str) -> None:
    unknown = sorted(set(table) - known)
    if unknown:
        raise GPError(f"{where}: unknown field {unknown[0]!r}; expected {', '.join(sorted(known))}")


def _unique(configurations: list[Configuration]) -> tuple[Configuration, ...]:
    names = [c.name for c in configurations]
    if len(set(names)) < len(names):
        raise GPError(f"configuration names must differ, got {', '.join(names)}")
    return tuple(configurations)


def _integer(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _positive(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and value > 0
