"""The run directory ``runs/NAME/`` and everything written into it.

- ``params.toml``: the parameters fully resolved, the seed included;
- ``evolution.csv``: one row per evaluation (see :data:`COLUMNS`);
- ``best.sexpr``, ``best.py``: the best of run and its controller module;
- ``summary.json``: the best's fitness, depth, size, evaluation and seed (Table 10's columns);
- ``fitness.png``: best so far and population mean over evaluations (Figures 16–17);
- ``failures.log``: every failed evaluation with the programs' stderr;
- ``individuals/ind-NNNNNN.sexpr|.py|.json``: every evaluation's files;
- ``checkpoint.json``: what ``gp evolve --resume`` goes on from.
"""

from __future__ import annotations

import csv
import json
import re
import shlex
import shutil
from dataclasses import astuple
from pathlib import Path
from typing import Any

from gp.errors import GPError
from gp.evaluate import evaluation_args
from gp.params import Params, load_file, resolve, to_toml
from gp.steady_state import Member, Row, State
from gp.tree import depth, size, to_sexpr
from primitives.atomic_write import write_atomically

COLUMNS = (
    "evaluation", "fitness", "best_so_far", "population_mean", "depth", "size", "seed",
    "origin", "seconds", "sim_seconds",
)  # fmt: skip
TIMING_COLUMNS = ("seconds", "sim_seconds")  # wall-clock figures: the only columns a rerun changes


# The start of one failures.log entry, as log_failure writes it.
_FAILURE_ENTRY = re.compile(r"^evaluation (\d+) \(seed ", re.MULTILINE)


class RunDir:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.params_file = path / "params.toml"
        self.csv = path / "evolution.csv"
        self.checkpoint = path / "checkpoint.json"
        self.failures = path / "failures.log"
        self.individuals = path / "individuals"

    @classmethod
    def create(cls, path: Path, params: Params, force: bool = False) -> RunDir:
        """A new run directory; an existing one is replaced only with ``force``."""
        occupied = (path.is_dir() and any(path.iterdir())) or path.is_file()
        if occupied:
            if not force:
                raise GPError(
                    f"run directory {path} already exists: choose another --out, "
                    f"--resume {path} to go on with it, or --force to replace it"
                )
            _remove(path)
        run = cls(path)
        run.individuals.mkdir(parents=True, exist_ok=True)
        run.params_file.write_text(to_toml(params))
        with open(run.csv, "w", newline="") as out:
            csv.writer(out).writerow(COLUMNS)
        return run

    @classmethod
    def open(cls, path: Path) -> RunDir:
        run = cls(path)
        if not run.params_file.is_file():
            raise GPError(f"{path} is not a run directory: it has no params.toml")
        return run

    def params(self) -> Params:
        return resolve(Params(), load_file(self.params_file), str(self.params_file))

    def truncate_csv(self, rows: int) -> None:
        """Keep the header and the first ``rows`` rows: those the checkpoint accounts for."""
        with open(self.csv, newline="") as handle:
            lines = list(csv.reader(handle))[: rows + 1]
        with open(self.csv, "w", newline="") as out:
            csv.writer(out).writerows(lines)

    def truncate_failures(self, rows: int) -> None:
        """Drop the entries of evaluations from ``rows`` on: a resumed run redoes them."""
        if not self.failures.is_file():
            return
        text = self.failures.read_text()
        for entry in _FAILURE_ENTRY.finditer(text):
            if int(entry.group(1)) >= rows:  # entries are written in evaluation order
                self.failures.write_text(text[: entry.start()])
                return

    def append(self, row: Row) -> None:
        with open(self.csv, "a", newline="") as out:
            csv.writer(out).writerow(_cells(row))

    def log_failure(self, row: Row, message: str) -> None:
        with open(self.failures, "a") as out:
            out.write(f"evaluation {row.evaluation} (seed {row.seed}): {message}\n\n")

    def finish(self, state: State, params: Params) -> dict[str, Any]:
        """best.sexpr, best.py, summary.json and fitness.png of the finished run."""
        best = _best(state)
        (self.path / "best.sexpr").write_text(to_sexpr(best.tree) + "\n")
        controller = self.individuals / f"ind-{best.evaluation:06d}.py"
        if controller.exists():
            shutil.copyfile(controller, self.path / "best.py")
        summary = _summary(state, best, params)
        # the command line that flies the best again and gives best_fitness exactly
        args = evaluation_args(self.path / "best.py", params, best.seed, out=None)
        summary["reproduce"] = shlex.join(["simulate", *args])
        write_atomically(self.path / "summary.json", json.dumps(summary, indent=2) + "\n")
        from gp.fitness_plot import plot_fitness  # matplotlib is slow to import: only at the end

        plot_fitness(self.csv, self.path / "fitness.png", title=self.path.name)
        return summary


def _cells(row: Row) -> list[object]:
    cells = list(astuple(row))
    return [repr(c) if isinstance(c, float) else c for c in cells]  # repr: exact round trip


def _best(state: State) -> Member:
    if state.best is None:
        raise GPError("the run has no best individual: no evaluation was inserted")
    return state.best


def _summary(state: State, best: Member, params: Params) -> dict[str, Any]:
    elapsed = state.elapsed
    return {
        "best_fitness": best.fitness,
        "best_depth": depth(best.tree),
        "best_size": size(best.tree),
        "best_evaluation": best.evaluation,
        "best_pseudo_generation": best.evaluation // params.population,
        "best_seed": best.seed,
        "best_sexpr": to_sexpr(best.tree),
        "evaluations": state.inserted,
        "population": params.population,
        "trials": params.trials,
        "map": params.map,
        "vehicles": params.vehicles,
        "time": params.time,
        "seed": params.seed,
        "failures": state.failures,
        "wall_seconds": elapsed,
        "evaluation_seconds": state.eval_seconds,
        "simulation_seconds": state.sim_seconds,
        "workers": params.worker_count,
        "pipeline": params.pipeline,
    }


def _remove(path: Path) -> None:
    """Remove an old run directory; anything else is refused, --force or not."""
    if path.is_symlink() or not path.is_dir() or not (path / "params.toml").exists():
        raise GPError(f"--force will not remove {path}: it is not a run directory")
    shutil.rmtree(path)
