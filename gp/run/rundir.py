"""The run directory ``runs/NAME/`` and everything written into it.

- ``params.toml``: the parameters fully resolved, the seed included;
- ``evolution.csv``: one row per evaluation (see :data:`COLUMNS`): its island, its
  objectives (:mod:`gp.engine.objectives`), its program, whether it is novel and flew, and
  the population's distinct programs too;
- ``best.sexpr``, ``best.py``: the best of run and its controller module;
- ``summary.json``: the best's fitness, depth, size, evaluation and seed (Table 10's columns);
- ``fitness.png``: best so far and population mean over evaluations (Figures 16–17);
- ``front.csv``, ``front/``, ``front.png``: under NSGA-II, the final non-dominated front
  (:mod:`gp.run.front`);
- ``failures.log``: every failed evaluation with the programs' stderr;
- ``individuals/ind-NNNNNN.sexpr|.py|.json``: every evaluation's files;
- ``checkpoint.json``: what ``gp evolve --resume`` goes on from;
- ``.lock``: held by the one process writing the directory (:mod:`gp.run.lock`).

Every file is replaced atomically, except the rows and failures appended as the run goes;
a write that fails names its file.
"""

from __future__ import annotations

import contextlib
import csv
import re
from pathlib import Path

from gp.engine.objectives import NAMES as OBJECTIVES
from gp.engine.population import Row
from gp.errors import GPError, naming_the_file
from gp.params import Params, load_file, resolve, to_toml
from gp.run.lock import DirectoryLock
from gp.run.outdir import claim
from primitives.atomic_write import remove_stale_temporaries, write_atomically
from primitives.csv_text import csv_line

_BEFORE = (
    "evaluation", "fitness", "best_so_far", "population_mean", "depth", "size", "seed",
    "origin", "island",
)  # fmt: skip
# the program (gp.engine.tree.program_id), whether it is new to the run, the distinct
# programs of the population after the insertion, and whether it flew (docs/model.md §9)
_DIVERSITY = ("program", "novel", "distinct", "flew")
_AFTER = ("seconds", "sim_seconds")


def columns(objectives: tuple[str, ...] = OBJECTIVES) -> tuple[str, ...]:
    """evolution.csv's columns for a run of these objectives (Params.objective_names)."""
    return (*_BEFORE, *objectives, *_DIVERSITY, *_AFTER)


COLUMNS = columns()  # a run's of the default objectives
TIMING_COLUMNS = ("seconds", "sim_seconds")  # wall-clock figures: the only columns a rerun changes


# The start of one failures.log entry, as log_failure writes it.
FAILURE_ENTRY = re.compile(r"^evaluation (\d+) \(seed ", re.MULTILINE)


class RunDir:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.params_file = path / "params.toml"
        self.csv = path / "evolution.csv"
        self.checkpoint = path / "checkpoint.json"
        self.failures = path / "failures.log"
        self.individuals = path / "individuals"
        self.summary = path / "summary.json"
        self.lock = DirectoryLock(path, "run directory")
        self.map_sha256: str | None = None  # the map file's digest at the start, for checkpoints
        # the run's objectives (Params.objective_names): evolution.csv's columns
        self.objectives: tuple[str, ...] = OBJECTIVES

    @classmethod
    def create(cls, path: Path, params: Params, force: bool = False) -> RunDir:
        """A new run directory, locked; an existing one is replaced only with ``force``,
        and only if it is a run directory that no process is writing."""
        run = cls(path)
        run.lock = claim(path, "run directory", None, _is_run_directory, force, resumable=True)
        run.objectives = params.objective_names
        try:
            with naming_the_file():
                run.individuals.mkdir(exist_ok=True)
                write_atomically(run.params_file, to_toml(params))
                write_atomically(run.csv, csv_line(columns(run.objectives)))
        except BaseException:
            run.release()
            raise
        return run

    @classmethod
    def open(cls, path: Path) -> RunDir:
        """An existing run directory, locked."""
        run = cls(path)
        if not run.params_file.is_file():
            raise GPError(f"{path} is not a run directory: it has no params.toml")
        run.lock.acquire()
        for folder in (run.path, run.individuals):  # what a killed run was writing
            remove_stale_temporaries(folder)
        with contextlib.suppress(GPError):  # (a bad params.toml: reported where it is read)
            run.objectives = run.params().objective_names
        return run

    def release(self) -> None:
        self.lock.release()

    def params(self) -> Params:
        return resolve(Params(), load_file(self.params_file), str(self.params_file))

    def write_params(self, params: Params) -> None:
        with naming_the_file():
            write_atomically(self.params_file, to_toml(params))

    def truncate_csv(self, rows: int) -> None:
        """Keep the header and the first ``rows`` rows: those the checkpoint accounts for."""
        with naming_the_file(), open(self.csv, newline="") as handle:
            lines = list(csv.reader(handle))[: rows + 1]
        with naming_the_file():
            write_atomically(self.csv, "".join(csv_line(line) for line in lines))

    def truncate_failures(self, rows: int) -> None:
        """Drop the entries of evaluations from ``rows`` on: a resumed run redoes them."""
        if not self.failures.is_file():
            return
        with naming_the_file():
            text = self.failures.read_text()
            for entry in FAILURE_ENTRY.finditer(text):
                if int(entry.group(1)) >= rows:  # entries are written in evaluation order
                    write_atomically(self.failures, text[: entry.start()])
                    return

    def failure_count(self) -> int:
        """The entries of failures.log: the failed evaluations written so far."""
        if not self.failures.is_file():
            return 0
        return len(FAILURE_ENTRY.findall(self.failures.read_text()))

    def append(self, row: Row) -> None:
        self._append(self.csv, csv_line(_cells(row, self.objectives)))

    def log_failure(self, row: Row, message: str) -> None:
        self._append(self.failures, f"evaluation {row.evaluation} (seed {row.seed}): {message}\n\n")

    def redraw_fitness(self, population: int) -> None:
        """Draw evolution.csv into fitness.png."""
        from gp.plots.fitness import plot_fitness  # matplotlib is slow to import: only to draw

        png = plot_fitness(self.csv, population, title=self.path.name)
        write_atomically(self.path / "fitness.png", png)

    def _append(self, path: Path, text: str) -> None:
        try:
            with open(path, "a", newline="") as out:
                out.write(text)
        except OSError as exc:
            raise GPError(f"cannot write {path}: {exc.strerror}") from None


def _cells(row: Row, names: tuple[str, ...]) -> list[object]:
    """The row's cells in columns(names)' order; objectives the evaluator did not give are
    empty."""
    objectives: list[object] = list(row.objectives) or [""] * len(names)
    before = [getattr(row, name) for name in _BEFORE]
    diversity = [row.program, int(row.novel), row.distinct, int(row.flew)]
    return before + objectives + diversity + [getattr(row, name) for name in _AFTER]


def _is_run_directory(path: Path) -> bool:
    return (path / "params.toml").exists()


MULTIRUN_PLAN = "multirun.json"  # gp multirun's plan of its runs (gp.experiments.multirun)


def is_multirun(path: Path) -> bool:
    """Whether ``path`` is a gp multirun directory: it holds the multirun's plan (it has a
    params.toml too, so it would pass for a run directory)."""
    return (path / MULTIRUN_PLAN).is_file()
