"""Every parameter of a GP run, with docs/model.md §9's defaults, resolved from layers.

Layers, later ones winning: the defaults below, a preset (``gp/presets/NAME.toml``), a
``--params FILE`` and single command-line options. A run directory's ``params.toml`` holds
the result fully resolved, the seed included, so ``--params runs/NAME/params.toml`` redoes
the same run. Files are flat TOML: one ``key = value`` per line.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from gp.errors import GPError
from gp.params_check import COEVOLUTION_PRESETS, DEFAULT_OBJECTIVES, problems
from gp.simulate_command import map_path
from primitives.config_files import load_toml, reject_unknown
from primitives.settings import field_types
from primitives.workers import worker_count

PRESETS = Path(__file__).parent / "presets"


@dataclass(frozen=True)
class Breeding:
    """The breeding parameters the operators read (a view of :class:`Params`;
    the operators of :mod:`gp.engine.operators` take it)."""

    tournament_size: int = 7
    crossover_prob: float = 0.9
    reproduction_prob: float = 0.1
    mutation_prob: float = 0.0
    internal_point_prob: float = 0.9
    max_depth: int = 17
    mutation_depth: int = 5
    # bloat control, off by default (docs/model.md §9)
    parsimony: bool = False  # lexicographic parsimony: of equal fitness, the smaller wins
    max_size: int = 0  # a child of more nodes is replaced by a copy of its parent; 0: none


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
    # a heterogeneous swarm: individuals of `trees` trees, tree k flown by roles[k] of the
    # vehicles (simulate's roles; they sum to vehicles). 1 and []: the thesis's one program
    trees: int = 1
    roles: tuple[int, ...] = ()
    # initialisation
    init_min_depth: int = 2
    init_max_depth: int = 6
    init_redraws: int = 100
    # breeding: the defaults are Breeding's, declared once
    tournament_size: int = Breeding.tournament_size
    crossover_prob: float = Breeding.crossover_prob
    reproduction_prob: float = Breeding.reproduction_prob
    mutation_prob: float = Breeding.mutation_prob
    internal_point_prob: float = Breeding.internal_point_prob
    max_depth: int = Breeding.max_depth
    mutation_depth: int = Breeding.mutation_depth
    parsimony: bool = Breeding.parsimony
    max_size: int = Breeding.max_size
    # "fitness": tournament on the fitness, uniform replacement (the thesis's); "nsga2":
    # steady-state NSGA-II over gp.engine.objectives.NAMES (gp.engine.nsga2)
    selection: str = "fitness"
    # the member a child replaces under selection "fitness": "uniform" (the thesis's, ECJ's
    # steadystate.params) or "tournament-worst" (the worst of replacement_size drawn)
    replacement: str = "uniform"
    replacement_size: int = 7
    # a copy (reproduction, or a child refused for its depth or size) keeps its parent's
    # fitness and is not flown again (ECJ: docs/model.md §9); false: copies fly new trials
    copy_fitness: bool = True
    # a program's fitness the mean over every trial flown for it in the run, in every member
    # holding it; memory_trials = M > 0: a program with M trials is not flown again
    program_memory: bool = False
    memory_trials: int = 0
    # a child whose program is already in its population is bred again, up to this often
    clone_retries: int = 0
    # the objectives NSGA-II selects on and a run records (gp.engine.objectives.CATALOGUE,
    # e.g. ["crashes", "fuel", "completion_time"]); []: gp.engine.objectives.NAMES
    objectives: tuple[str, ...] = ()
    # optional fitness terms (docs/model.md §7), "fuel=0.01, completion_time=5": each
    # weight times the trial's fuel or completion time is added to its fitness
    fitness_terms: str = ""
    # island model (gp.engine.islands): `islands` populations of `population` each, evaluations
    # counted over all of them; every migration_interval evaluations each island's best
    # `migrants` replace random members of the next island (a ring). 1: one population
    islands: int = 1
    migration_interval: int = 100
    migrants: int = 2
    # competitive coevolution (gp coevolve, gp.coevolution): each evaluation of one team's
    # child flies it against the other population's opponents of this scheme (ECJ's names),
    # opponent_k of them drawn at random, and the other team's hall_of_fame latest champions
    opponents: str = "elite+random"
    opponent_k: int = 2
    hall_of_fame: int = 5
    # child i is bred once children 0 .. i - breed_ahead have been inserted (1: pure steady state)
    breed_ahead: int = 4
    worst_fitness: float = WORST_FITNESS
    # the best of run re-flown at the end on this many fresh trials (0: not validated)
    validation_trials: int = 100
    # the champion: the `champions` best distinct programs of the run (by in-run fitness)
    # flown on champion_trials fresh trials; the best of them reported on the validation's
    champions: int = 10
    champion_trials: int = 20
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
    def objective_names(self) -> tuple[str, ...]:
        """The run's objectives: those chosen, else gp.engine.objectives.NAMES."""
        return self.objectives or DEFAULT_OBJECTIVES

    @property
    def total_population(self) -> int:
        """Members of all islands together: a pseudo-generation's evaluations."""
        return self.population * self.islands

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
    for problem in problems({f.name: getattr(params, f.name) for f in fields(params)}):
        raise GPError(f"bad parameters: {problem}")


def resolve(base: Params, changes: dict[str, Any], source: str = "options") -> Params:
    """``base`` with ``changes`` applied; unknown keys and wrong types are GPErrors."""
    return dataclasses.replace(base, **_typed(changes, source))


def _typed(changes: dict[str, Any], source: str) -> dict[str, Any]:
    """``changes`` typed as the parameters are; unknown keys and wrong types are GPErrors
    naming ``source``."""
    types = field_types(Params)
    reject_unknown(changes, types, source, GPError, noun="parameter")
    return {key: _coerce(key, value, types[key], source) for key, value in changes.items()}


def _coerce(key: str, value: Any, kind: Any, source: str) -> Any:
    if typing.get_origin(kind) is tuple:
        return _coerce_tuple(key, value, typing.get_args(kind)[0], source)
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if (isinstance(value, bool) and kind is not bool) or not isinstance(value, kind):
        raise GPError(f"{source}: {key} must be {kind.__name__}, got {value!r}")
    return value


def _coerce_tuple(key: str, value: Any, item: type, source: str) -> tuple:
    """A list of ``item`` (as TOML writes it) or a tuple of them, as a tuple."""
    if isinstance(value, list | tuple) and all(
        isinstance(v, item) and not isinstance(v, bool) for v in value
    ):
        return tuple(value)
    raise GPError(f"{source}: {key} must be a list of {item.__name__}, got {value!r}")


def load_file(path: Path) -> dict[str, Any]:
    """A parameter file's keys and values (flat TOML); checked by :func:`resolve`."""
    return load_toml(path, "parameter file", GPError)


def preset_names(coevolution: bool | None = None) -> list[str]:
    """The shipped presets: all of them, or only gp coevolve's (``coevolution`` True,
    COEVOLUTION_PRESETS) or only those of a run of one swarm, gp evolve's and gp
    multirun's (False)."""
    names = sorted(p.stem for p in PRESETS.glob("*.toml"))
    if coevolution is None:
        return names
    return [name for name in names if (name in COEVOLUTION_PRESETS) == coevolution]


def build(
    preset: str | None = None,
    params_file: Path | None = None,
    options: dict[str, Any] | None = None,
    first: Callable[[dict[str, Any]], Iterator[str]] | None = None,
    what: str = "bad parameters",
) -> Params:
    """Defaults, then the preset, then the file, then the options (None values skipped),
    checked once all are applied (a layer may mend what an earlier one left out of
    range); ``first`` finds the problems of a command's own (gp coevolve's) before the
    general ones, each a GPError ``WHAT: problem``."""
    changes: dict[str, Any] = {}
    if preset is not None:
        if preset not in preset_names():
            raise GPError(
                f"unknown preset {preset!r}; expected one of: {', '.join(preset_names())}"
            )
        changes |= _typed(load_file(PRESETS / f"{preset}.toml"), f"preset {preset}")
    if params_file is not None:
        layer = _absolute_map(load_file(params_file), params_file.parent)
        changes |= _typed(layer, str(params_file))
    given = {k: v for k, v in (options or {}).items() if v is not None}
    changes |= _typed(_absolute_map(given, Path.cwd()), "options")
    if first is not None:
        defaults = {f.name: f.default for f in fields(Params)}
        for problem in first(defaults | changes):
            raise GPError(f"{what}: {problem}")
    return Params(**changes)


def _absolute_map(layer: dict[str, Any], base: Path) -> dict[str, Any]:
    """The layer with a map file's path made absolute (a parameter file's against its own
    folder, an option's against the working directory), so that params.toml names the
    same file from anywhere (``--resume`` from another directory)."""
    if not isinstance(layer.get("map"), str):
        return layer
    path = map_path(layer["map"], base)
    try:
        path.encode("utf-8")
    except UnicodeEncodeError:
        raise GPError(f"map {layer['map']!r}: expected a path that is valid UTF-8") from None
    return {**layer, "map": path}


def to_toml(params: Params, comments: Mapping[str, str] | None = None) -> str:
    """Flat TOML, one ``key = value`` line per field, readable by :func:`load_file`;
    ``comments`` follow their field's value (``# ...``)."""
    notes = comments or {}
    lines = [
        f"{f.name} = {_toml_value(getattr(params, f.name))}"
        + (f"  # {notes[f.name]}" if f.name in notes else "")
        for f in fields(Params)
    ]
    return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return toml_string(value)
    if isinstance(value, tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def toml_string(text: str) -> str:
    """``text`` as a TOML basic string: quotes, backslashes and control characters escaped
    (a map path may hold a newline).

    >>> print(toml_string('a "b"\\nc'))
    "a \\"b\\"\\nc"
    """
    escaped = []
    for char in text:
        if char in '"\\':
            escaped.append("\\" + char)
        elif ord(char) < 0x20 or ord(char) == 0x7F:
            escaped.append(_SHORT_ESCAPES.get(char, f"\\u{ord(char):04X}"))
        else:
            escaped.append(char)
    return '"' + "".join(escaped) + '"'


_SHORT_ESCAPES = {"\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}
