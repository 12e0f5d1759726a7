"""Every parameter of a GP run, with SPEC §8's defaults, resolved from layers.

Layers, later ones winning: the defaults below, a preset (``gp/presets/NAME.toml``), a
``--params FILE`` and single command-line options. A run directory's ``params.toml`` holds
the result fully resolved, the seed included, so ``--params runs/NAME/params.toml`` redoes
the same run. Files are flat TOML: one ``key = value`` per line.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from gp.errors import GPError
from gp.operators import Breeding
from primitives.config_files import load_toml, reject_unknown
from primitives.settings import field_types
from primitives.workers import worker_count

PRESETS = Path(__file__).parent / "presets"

# Fitness of an individual whose conversion or simulation failed: finite, so that means,
# CSV files and plots stay numeric, and far above any fitness a simulation gives.
WORST_FITNESS = 1.0e12


@dataclass(frozen=True)
class Params:
    """One GP run. Results depend on every field except ``workers``, ``timeout`` and
    ``pipeline``, which change only the speed."""

    primitive_set: str = "T0"
    population: int = 350
    evaluations: int = 2100  # the initial population included
    seed: int = 4357
    # simulation of one evaluation
    map: str = "baseline"
    trials: int = 5
    vehicles: int = 20
    time: float = 160.0
    max_speed: float = 0.0  # 0: the simulator's default
    # any other simulator parameter, as simulate's --set: "sensor_noise=0.1, actuator_noise=0.05"
    simulate_settings: str = ""
    # initialisation
    init_min_depth: int = 2
    init_max_depth: int = 6
    init_redraws: int = 100
    # breeding: the defaults are the operators' own (gp.operators.Breeding), declared once
    tournament_size: int = Breeding.tournament_size
    crossover_prob: float = Breeding.crossover_prob
    reproduction_prob: float = Breeding.reproduction_prob
    mutation_prob: float = Breeding.mutation_prob
    internal_point_prob: float = Breeding.internal_point_prob
    max_depth: int = Breeding.max_depth
    mutation_depth: int = Breeding.mutation_depth
    parsimony: bool = Breeding.parsimony
    max_size: int = Breeding.max_size
    # child i is bred once children 0 .. i - breed_ahead have been inserted (1: pure steady state)
    breed_ahead: int = 4
    worst_fitness: float = WORST_FITNESS
    # speed only
    workers: int = 0  # 0: the number of cores
    timeout: float = 300.0  # seconds one convert or simulate call may take
    pipeline: str = "serve"  # "serve": long-lived servers; "process": one process per call

    def __post_init__(self) -> None:
        _check(self)

    @property
    def breeding(self) -> Breeding:
        names = {f.name for f in fields(Breeding)}
        return Breeding(**{name: getattr(self, name) for name in names})

    @property
    def worker_count(self) -> int:
        return worker_count(self.workers)

    def replace(self, **changes: Any) -> Params:
        return resolve(self, changes)


def _check(params: Params) -> None:
    from primitives import primitive_set

    try:
        primitive_set(params.primitive_set)
    except ValueError as exc:
        raise GPError(str(exc)) from None
    rules = [
        (params.population >= 2, "population must be at least 2"),
        (params.evaluations >= params.population, "evaluations must be >= population"),
        (params.trials >= 1, "trials must be >= 1"),
        (
            2 <= params.init_min_depth <= params.init_max_depth,
            "need 2 <= init_min_depth <= init_max_depth",
        ),
        (params.init_max_depth <= params.max_depth, "init_max_depth must be <= max_depth"),
        (params.tournament_size >= 1, "tournament_size must be >= 1"),
        (params.max_size >= 0, "max_size must be >= 0 (0: no limit)"),
        (params.breed_ahead >= 1, "breed_ahead must be >= 1"),
        (
            min(params.crossover_prob, params.reproduction_prob, params.mutation_prob) >= 0,
            "operator probabilities must be >= 0",
        ),
        (
            params.crossover_prob + params.reproduction_prob + params.mutation_prob > 0,
            "operator probabilities must not all be 0",
        ),
        (
            math.isfinite(params.worst_fitness),
            "worst_fitness must be finite (means and CSV files stay numeric)",
        ),
        (
            params.pipeline in ("serve", "process"),
            f"pipeline must be 'serve' or 'process', not {params.pipeline!r}",
        ),
        (params.workers >= 0 and params.timeout > 0, "workers must be >= 0 and timeout > 0"),
    ]
    for ok, message in rules:
        if not ok:
            raise GPError(f"bad parameters: {message}")


def resolve(base: Params, changes: dict[str, Any], source: str = "options") -> Params:
    """``base`` with ``changes`` applied; unknown keys and wrong types are GPErrors."""
    types = field_types(Params)
    reject_unknown(changes, types, source, GPError, noun="parameter")
    checked = {key: _coerce(key, value, types[key], source) for key, value in changes.items()}
    return dataclasses.replace(base, **checked)


def _coerce(key: str, value: Any, kind: type, source: str) -> Any:
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if (isinstance(value, bool) and kind is not bool) or not isinstance(value, kind):
        raise GPError(f"{source}: {key} must be {kind.__name__}, got {value!r}")
    return value


def load_file(path: Path) -> dict[str, Any]:
    """A parameter file's keys and values (flat TOML); checked by :func:`resolve`."""
    return load_toml(path, "parameter file", GPError)


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESETS.glob("*.toml"))


def build(
    preset: str | None = None,
    params_file: Path | None = None,
    options: dict[str, Any] | None = None,
) -> Params:
    """Defaults, then the preset, then the file, then the options (None values skipped)."""
    params = Params()
    if preset is not None:
        if preset not in preset_names():
            raise GPError(
                f"unknown preset {preset!r}; expected one of: {', '.join(preset_names())}"
            )
        params = resolve(params, load_file(PRESETS / f"{preset}.toml"), f"preset {preset}")
    if params_file is not None:
        params = resolve(params, load_file(params_file), str(params_file))
    given = {k: v for k, v in (options or {}).items() if v is not None}
    return resolve(params, given)


def to_toml(params: Params) -> str:
    """Flat TOML, one ``key = value`` line per field, readable by :func:`load_file`."""
    lines = [f"{f.name} = {_toml_value(getattr(params, f.name))}" for f in fields(Params)]
    return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(value)
