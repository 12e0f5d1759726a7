"""The run's checkpoint: a JSON file replaced atomically, so a kill at any moment leaves
either the previous checkpoint or the new one, never a torn file.

It holds the whole :class:`gp.engine.steady_state.State`: the population (every island's, with
each member's objectives), the children bred but not yet inserted (whether each flies, and
a copy's inherited figures), the archive of every program evaluated
(:mod:`gp.engine.memory`), the counters, the best of run and the Mersenne Twister's state. Trees are
stored as s-expressions. It also records the parameters the run was made with and their
SHA-256 digest, so that ``--resume`` can tell a ``params.toml`` edited since
(:mod:`gp.run.verify`), and, when the map is a file, that file's SHA-256 as it was when the run
started: params.toml holds only its path, and an edited map would change the run's results
silently. A checkpoint written before the map's digest was recorded has none (it still
loads; its map is then taken as it is at the resume).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from gp.engine.jobs import Inherited, Job
from gp.engine.memory import ProgramRecord
from gp.engine.population import Member, State
from gp.engine.tree import parse_trees, text_of
from gp.errors import GPError
from gp.params import Params
from gp.simulate_command import is_map_name
from primitives.atomic_write import write_atomically

# 2: the parameters and their digest are recorded; 3: members' objectives; 4: the archive of
# programs, and children that do not fly (copies keep their parent's fitness, as in ECJ)
VERSION = 4
SPEED_ONLY = ("workers", "timeout", "pipeline")  # parameters that change only the speed


@dataclass(frozen=True)
class Checkpoint:
    state: State
    params: dict[str, Any]  # the result-affecting parameters the run was made with
    map_sha256: str | None = None  # the map file's digest at the start; None: a shipped map


# Parameters added after checkpoints existed, recorded only away from their default: a
# run that does not use them has the checkpoint it had before (and resumes across the change)
ADDED_LATER = (
    "trees", "roles", "objectives", "fitness_terms", "opponents", "opponent_k", "hall_of_fame",
)  # fmt: skip


def recorded(params: Params) -> dict[str, Any]:
    """The parameters a run's results depend on, as the checkpoint records them (JSON's
    values: a tuple as a list)."""
    values = {}
    for f in fields(Params):
        value = getattr(params, f.name)
        if f.name in SPEED_ONLY or (f.name in ADDED_LATER and value == f.default):
            continue
        values[f.name] = list(value) if isinstance(value, tuple) else value
    return values


def digest(values: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(values, sort_keys=True).encode()).hexdigest()


def map_sha256(map_name: str) -> str | None:
    """The SHA-256 of the map file ``map_name`` names; None for a shipped map's name (its
    content comes with the program)."""
    if is_map_name(map_name):
        return None
    try:
        return hashlib.sha256(Path(map_name).read_bytes()).hexdigest()
    except OSError as exc:
        raise GPError(f"cannot read the map file {map_name}: {exc.strerror or exc}") from None


def save(path: Path, state: State, params: Params, map_digest: str | None = None) -> None:
    """Write the checkpoint; ``map_digest`` is the map file's digest taken when the run
    started (never the file's now: it may have been edited under the run)."""
    data = state_entry(state)
    data["params"] = recorded(params)
    data["params_sha256"] = digest(data["params"])
    data["map_sha256"] = map_digest
    write_atomically(path, json.dumps(data))


def load(path: Path) -> Checkpoint:
    with reading(path):
        data = checked_object(path, VERSION)
        params, map_digest = params_and_map(data)
        return Checkpoint(state_from(data), params, map_digest)


@contextmanager
def reading(path: Path) -> Iterator[None]:
    """A checkpoint's reading, its failures GPError naming it (a missing one, or one that is
    not what this gp writes)."""
    try:
        yield
    except FileNotFoundError:
        raise GPError(f"no checkpoint at {path}: was the run started?") from None
    except (OSError, ValueError, KeyError, TypeError, AttributeError, GPError) as exc:
        raise GPError(f"unreadable checkpoint {path}: {exc}") from None


def checked_object(path: Path, version: int, kind: str | None = None) -> dict[str, Any]:
    """The checkpoint's JSON object; ValueError unless it is of this ``version`` and
    ``kind`` (None: gp evolve's, which has no kind), so that another kind's checkpoint is
    told as such, not as another version."""
    data = json.loads(path.read_text())
    if not isinstance(data, dict):
        raise ValueError(f"expected a JSON object, got {type(data).__name__}")
    if data.get("kind") != kind:
        expected = f"a {kind} checkpoint" if kind is not None else "gp evolve's checkpoint"
        raise ValueError(f"expected {expected}, got kind {data.get('kind')!r}")
    if data.get("version") != version:
        raise ValueError(
            f"version {data.get('version')!r}, expected {version} (another version of "
            "gp wrote it: this one cannot resume it)"
        )
    return data


def params_and_map(data: dict) -> tuple[dict[str, Any], str | None]:
    """The parameters and the map's digest a checkpoint records (of a run or of a
    coevolution); ValueError if the parameters do not match their digest."""
    params = data["params"]
    if not isinstance(params, dict) or digest(params) != data["params_sha256"]:
        raise ValueError("its parameters do not match their digest (edited by hand?)")
    map_digest = data.get("map_sha256")  # absent from checkpoints written before it
    if map_digest is not None and not isinstance(map_digest, str):
        raise ValueError(f"map_sha256 {map_digest!r}: expected a hex digest or null")
    return params, map_digest


def member_entry(m: Member) -> list:
    """A member as the checkpoint stores it (:func:`member_from` reads it back)."""
    return [text_of(m.trees), m.fitness, m.evaluation, m.seed, list(m.objectives)]


def _job(j: Job) -> list:
    entry = [j.evaluation, text_of(j.trees), j.seed, j.origin, j.flies]
    if j.inherited is not None:
        entry += [j.inherited.fitness, j.inherited.seed, list(j.inherited.objectives)]
    return entry


def _record(name: str, r: ProgramRecord) -> list:
    sums = r.objective_sums
    return [name, r.first_evaluation, r.evaluations, r.flights, r.fitness_sum, sums, r.last_seed]


def state_entry(state: State) -> dict:
    """The loop's state as the checkpoint stores it (:func:`state_from` reads it back)."""
    version, internal, gauss = state.rng_state
    return {
        "version": VERSION,
        "population": [member_entry(m) for m in state.population],
        "pending": [_job(j) for j in state.pending],
        "programs": [_record(name, r) for name, r in state.programs.items()],
        "flights_saved": state.flights_saved,
        "next_evaluation": state.next_evaluation,
        "inserted": state.inserted,
        "best": member_entry(state.best) if state.best else None,
        "elapsed": state.elapsed,
        "sim_seconds": state.sim_seconds,
        "eval_seconds": state.eval_seconds,
        "failures": state.failures,
        "rng_state": [version, list(internal), gauss],
    }


def member_from(entry: list) -> Member:
    text, fitness, evaluation, seed, objectives = entry
    values = tuple(float(v) for v in objectives)
    return Member(parse_trees(text), float(fitness), int(evaluation), int(seed), values)


def state_from(data: dict) -> State:
    member = member_from

    def job(entry: list) -> Job:
        evaluation, text, seed, origin, flies, *copy = entry
        inherited = None
        if copy:
            fitness, parent_seed, objectives = copy
            values = tuple(float(v) for v in objectives)
            inherited = Inherited(float(fitness), int(parent_seed), values)
        trees = parse_trees(text)
        return Job(int(evaluation), trees, int(seed), str(origin), bool(flies), inherited)

    def record(entry: list) -> tuple[str, ProgramRecord]:
        name, first, evaluations, flights, total, sums, last_seed = entry
        values = [float(v) for v in sums]
        kept = ProgramRecord(int(first), int(evaluations), int(flights), float(total), values)
        kept.last_seed = int(last_seed)
        return str(name), kept

    version, internal, gauss = data["rng_state"]
    return State(
        population=[member(m) for m in data["population"]],
        pending=[job(j) for j in data["pending"]],
        next_evaluation=int(data["next_evaluation"]),
        inserted=int(data["inserted"]),
        best=member(data["best"]) if data["best"] else None,
        elapsed=float(data["elapsed"]),
        sim_seconds=float(data["sim_seconds"]),
        eval_seconds=float(data["eval_seconds"]),
        failures=int(data["failures"]),
        rng_state=(int(version), tuple(int(x) for x in internal), gauss),
        programs=dict(record(r) for r in data["programs"]),
        flights_saved=int(data["flights_saved"]),
    )
