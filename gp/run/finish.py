"""The end of a run: best.sexpr, best.py, summary.json and fitness.png (and under NSGA-II
the final non-dominated front: :mod:`gp.run.front`); when the run chose a champion
(:mod:`gp.evaluation.champion`), champion.sexpr, champion.py and champions.csv (every
candidate, its rank, in-run fitness and fitness on the trials that chose).

``summary.json`` holds Table 10's columns for the best of run, the run's counters, the
command line that flies the best again and gives its recorded fitness exactly
(``reproduce``, with absolute paths, so it works as printed from anywhere), and, when the
run validated its best (:mod:`gp.evaluation.validate`), the validated fitness on fresh trials.
"""

from __future__ import annotations

import json
import os
import shlex
from pathlib import Path
from typing import Any

from gp.engine.population import Member, State
from gp.engine.tree import parse_trees, text_of, trees_depth, trees_size
from gp.errors import GPError, naming_the_file
from gp.evaluation.champion import CANDIDATE_FIELDS, Champion
from gp.evaluation.individual import evaluation_args, individual_files
from gp.evaluation.programs import program_path
from gp.params import Params
from gp.run.rundir import RunDir
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text
from primitives.individual import individual_text


def finish(
    run_dir: RunDir,
    state: State,
    params: Params,
    validated: dict[str, Any] | None = None,
    champion: Champion | None = None,
) -> dict[str, Any]:
    """Write the finished run's files; its summary."""
    best = best_of(state)
    module = individual_files(run_dir.individuals, best.evaluation)[1]
    best_py = run_dir.path / "best.py"
    with naming_the_file():
        write_atomically(run_dir.path / "best.sexpr", individual_text(best.trees))
        if module.exists():
            write_atomically(best_py, module.read_bytes())
        summary = _summary(state, best, params) | (validated or {})
        if champion is not None:
            summary |= champion.fields | _write_champion(run_dir, champion)
        if params.selection == "nsga2":
            from gp.run.front import write_front

            summary["front_size"] = write_front(run_dir, state, params)
        summary["reproduce"] = reproduce_line(best_py, params, best.seed)
        write_atomically(run_dir.summary, json.dumps(summary, indent=2) + "\n")
        run_dir.redraw_fitness(params.total_population)
    return summary


def _write_champion(run_dir: RunDir, champion: Champion) -> dict[str, Any]:
    """champions.csv, and the champion's .sexpr and .py; its text, depth and size."""
    if not champion.candidates and champion.evaluation is None:
        return {}  # none was chosen (summary.json's champion_failure says why)
    table = csv_text(CANDIDATE_FIELDS, champion.candidates)
    write_atomically(run_dir.path / "champions.csv", table)
    if champion.evaluation is None:
        return {}
    sexpr, module, _ = individual_files(run_dir.individuals, champion.evaluation)
    write_atomically(run_dir.path / "champion.sexpr", sexpr.read_bytes())
    write_atomically(run_dir.path / "champion.py", module.read_bytes())
    trees = parse_trees(sexpr.read_text())
    return {
        "champion_sexpr": text_of(trees),
        "champion_depth": trees_depth(trees),
        "champion_size": trees_size(trees),
    }


def reproduce_line(best_py: Path, params: Params, seed: int) -> str:
    """The simulate command that gives the best's recorded fitness, as printed."""
    args = evaluation_args(Path(os.path.abspath(best_py)), params, seed, out=None)
    return shlex.join([os.path.abspath(program_path("simulate")), *args])


def best_of(state: State) -> Member:
    if state.best is None:
        raise GPError("the run has no best individual: no evaluation was inserted")
    return state.best


def _summary(state: State, best: Member, params: Params) -> dict[str, Any]:
    return {
        "best_fitness": best.fitness,
        "best_depth": trees_depth(best.trees),
        "best_size": trees_size(best.trees),
        "best_evaluation": best.evaluation,
        "best_pseudo_generation": best.evaluation // params.total_population,
        "best_seed": best.seed,
        "best_sexpr": text_of(best.trees),
        "evaluations": state.inserted,
        "population": params.population,
        "islands": params.islands,
        "selection": params.selection,
        "trials": params.trials,
        "map": params.map,
        "vehicles": params.vehicles,
        "time": params.time,
        "seed": params.seed,
        "failures": state.failures,
        "flights_saved": state.flights_saved,
        "distinct_programs": len(state.programs),
        "wall_seconds": state.elapsed,
        "evaluation_seconds": state.eval_seconds,
        "simulation_seconds": state.sim_seconds,
        "workers": params.worker_count,
        "pipeline": params.pipeline,
    }


def validation_line(summary: dict[str, Any]) -> str | None:
    """A finished run's "validated on N fresh trials: mean M, std S", if it was validated."""
    if summary.get("validated_fitness") is None:
        return None
    std = summary.get("validated_std")
    return (
        f"validated on {summary['validation_trials']} fresh trials: mean "
        f"{summary['validated_fitness']:.6g}" + (f", std {std:.6g}" if std else "")
    )


def champion_line(summary: dict[str, Any]) -> str | None:
    """A finished run's champion: which of its best programs, and its figure on the
    validation trials (those that chose it were others)."""
    summary = summary_fields(summary)
    if summary.get("champion_fitness") is None:
        return None
    return (
        f"champion (program {summary['champion_rank']} of the run's "
        f"{summary['champion_candidates']} best, size {summary['champion_size']}, chosen on "
        f"{summary['champion_selection_trials']} fresh trials): mean "
        f"{summary['champion_fitness']:.6g} on the same {summary['champion_fitness_trials']} "
        "trials; champion.sexpr, champion.py"
    )


# summary.json's fields renamed since runs were written, old name: new name.
# champion_trials was the trials of the champion's figure, while params.toml's
# champion_trials is the trials that chose it: one name, two meanings
RENAMED = {"champion_trials": "champion_fitness_trials"}


def summary_fields(summary: dict[str, Any]) -> dict[str, Any]:
    """A run's summary.json by today's names: a run written before a field was renamed
    (RENAMED) is read as if written now; every reader of those fields reads through here."""
    fields = dict(summary)
    for old, new in RENAMED.items():
        if old in fields and new not in fields:
            fields[new] = fields.pop(old)
    return fields
