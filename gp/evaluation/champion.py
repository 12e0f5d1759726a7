"""The run's champion (docs/model.md §9): the best of its best programs on fresh trials.

The best of run is the lowest of many noisy draws, so it is optimistic, and the program that
drew it is often not the best the run found. At the end of a run the ``champions`` best
distinct programs the run evaluated (by in-run fitness, the mean over all their flights;
from the run's archive, :mod:`gp.engine.memory`, so a program the population lost still
counts) fly the same ``champion_trials`` fresh trials, set A. The lowest mean on A is the
champion, and its reported figure is flown on a second set, B, the best of run's
validation trials (:mod:`gp.evaluation.validate`): the set that chose it cannot flatter it,
and the champion and the best of run are compared on the same trials.

Set A's seeds come from ``SeedSequence([run_seed, 2**32 + 1, attempt])`` and meet neither
an evaluation's trials nor set B's.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gp.engine.memory import best_programs
from gp.engine.population import State
from gp.evaluation.individual import individual_files
from gp.evaluation.validate import (
    VALIDATION_STREAM,
    Simulate,
    fly_trials,
    fresh_seed,
    spread,
    validation_seed,
)
from gp.params import Params

CHAMPION_STREAM = VALIDATION_STREAM + 1
CANDIDATE_FIELDS = (
    "rank", "program", "evaluation", "flights", "in_run_fitness", "selection_fitness",
    "selection_std",
)  # fmt: skip


@dataclass(frozen=True)
class Champion:
    """The champion's summary fields, its evaluation's files and every candidate's row."""

    fields: dict[str, Any]
    evaluation: int | None  # the evaluation whose .sexpr and .py are the champion's
    candidates: list[dict[str, Any]]


def choose(
    individuals: Path,
    state: State,
    params: Params,
    validated: dict[str, Any] | None,
    simulate: Simulate | None = None,
) -> Champion:
    """Fly the candidates on set A, report the best on set B; a failure to fly says why in
    ``champion_failure`` (the run's own result stands)."""
    names = best_programs(state.programs, params.champions)
    count, evaluations = params.champion_trials, state.inserted
    b_seed = validation_seed(params.seed, evaluations, params.trials, params.validation_trials)
    a_seed = fresh_seed(
        params.seed, evaluations, params.trials, count, CHAMPION_STREAM,
        avoid=((b_seed, params.validation_trials),),
    )  # fmt: skip
    fields: dict[str, Any] = {"champion_selection_trials": count, "champion_selection_seed": a_seed}
    rows: list[dict[str, Any]] = []
    try:
        for rank, name in enumerate(names, start=1):
            record = state.programs[name]
            module = individual_files(individuals, record.first_evaluation)[1]
            values = fly_trials(module, params, a_seed, count, simulate)
            rows.append({
                "rank": rank, "program": name, "evaluation": record.first_evaluation,
                "flights": record.flights, "in_run_fitness": record.fitness,
                "selection_fitness": statistics.fmean(values),
                "selection_std": statistics.stdev(values) if count > 1 else None,
            })  # fmt: skip
        if not rows:
            raise ValueError("no program of the run flew without failing")
        best = min(rows, key=lambda row: (row["selection_fitness"], row["rank"]))
        fields |= _described(best, len(rows))
        fields |= _reported(best, individuals, state, params, validated, b_seed, simulate)
    except ValueError as exc:
        return Champion(
            fields | {"champion_fitness": None, "champion_failure": str(exc)}, None, rows
        )
    return Champion(fields, best["evaluation"], rows)


def _described(best: dict[str, Any], candidates: int) -> dict[str, Any]:
    return {
        "champion_candidates": candidates,
        "champion_rank": best["rank"],
        "champion_program": best["program"],
        "champion_evaluation": best["evaluation"],
        "champion_flights": best["flights"],
        "champion_in_run_fitness": best["in_run_fitness"],
        "champion_selection_fitness": best["selection_fitness"],
    }


def _reported(
    best: dict[str, Any],
    individuals: Path,
    state: State,
    params: Params,
    validated: dict[str, Any] | None,
    b_seed: int,
    simulate: Simulate | None,
) -> dict[str, Any]:
    """The champion's figures on set B: the best of run's, when it is the same program."""
    # the trials of its reported figure (set B's); params' champion_trials is set A's count
    fields: dict[str, Any] = {
        "champion_fitness_trials": params.validation_trials,
        "champion_seed": b_seed,
    }
    same = state.best is not None and state.best.program == best["program"]
    if same and validated and validated.get("validated_fitness") is not None:
        names = ("fitness", "std", "min", "max")
        return fields | {f"champion_{n}": validated[f"validated_{n}"] for n in names}
    module = individual_files(individuals, best["evaluation"])[1]
    values = fly_trials(module, params, b_seed, params.validation_trials, simulate)
    return fields | {"champion_" + name: value for name, value in spread(values).items()}
