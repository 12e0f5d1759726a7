"""The run's checkpoint: a JSON file replaced atomically, so a kill at any moment leaves
either the previous checkpoint or the new one, never a torn file.

It holds the whole :class:`gp.steady_state.State`: the population, the children bred but
not yet inserted, the counters, the best of run and the Mersenne Twister's state. Trees are
stored as s-expressions.
"""

from __future__ import annotations

import json
from pathlib import Path

from gp.errors import GPError
from gp.evaluate import Job
from gp.steady_state import Member, State
from gp.tree import parse, to_sexpr
from primitives.atomic_write import write_atomically

VERSION = 1


def save(path: Path, state: State) -> None:
    write_atomically(path, json.dumps(_to_dict(state)))


def load(path: Path) -> State:
    try:
        data = json.loads(path.read_text())
        if data.get("version") != VERSION:
            raise ValueError(f"version {data.get('version')!r}, expected {VERSION}")
        return _from_dict(data)
    except FileNotFoundError:
        raise GPError(f"no checkpoint at {path}: was the run started?") from None
    except (OSError, ValueError, KeyError, TypeError, GPError) as exc:
        raise GPError(f"unreadable checkpoint {path}: {exc}") from None


def _member(m: Member) -> list:
    return [to_sexpr(m.tree), m.fitness, m.evaluation, m.seed]


def _to_dict(state: State) -> dict:
    version, internal, gauss = state.rng_state
    return {
        "version": VERSION,
        "population": [_member(m) for m in state.population],
        "pending": [[j.evaluation, to_sexpr(j.tree), j.seed, j.origin] for j in state.pending],
        "next_evaluation": state.next_evaluation,
        "inserted": state.inserted,
        "best": _member(state.best) if state.best else None,
        "elapsed": state.elapsed,
        "sim_seconds": state.sim_seconds,
        "eval_seconds": state.eval_seconds,
        "failures": state.failures,
        "rng_state": [version, list(internal), gauss],
    }


def _from_dict(data: dict) -> State:
    def member(entry: list) -> Member:
        sexpr, fitness, evaluation, seed = entry
        return Member(parse(sexpr), float(fitness), int(evaluation), int(seed))

    version, internal, gauss = data["rng_state"]
    return State(
        population=[member(m) for m in data["population"]],
        pending=[Job(e, parse(s), seed, origin) for e, s, seed, origin in data["pending"]],
        next_evaluation=int(data["next_evaluation"]),
        inserted=int(data["inserted"]),
        best=member(data["best"]) if data["best"] else None,
        elapsed=float(data["elapsed"]),
        sim_seconds=float(data["sim_seconds"]),
        eval_seconds=float(data["eval_seconds"]),
        failures=int(data["failures"]),
        rng_state=(version, tuple(internal), gauss),
    )
