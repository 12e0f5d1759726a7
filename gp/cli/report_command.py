"""``gp report RUN_DIR``: the state of a running or finished run, and its plot redrawn.

It only reads the run (params.toml, checkpoint.json, evolution.csv, failures.log,
summary.json) and replaces fitness.png atomically, so it may be used while the run goes
on: it is no second writer of the run's results.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import click

from gp.cli.coevolution_report import coevolution_lines
from gp.errors import GPError, reported_on_the_command_line
from gp.plots import diversity
from gp.run import checkpoint
from gp.run.coevolve_dir import CoRunDir, is_coevolution_run
from gp.run.finish import champion_line, validation_line
from gp.run.guide import run_status
from gp.run.rundir import RunDir, is_multirun
from primitives.streams import write_stdout


@click.command("report")
@click.argument("run_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
def report(run_dir: Path) -> None:
    """Print the state of the run in RUN_DIR (evaluations, best and mean fitness, rate,
    failures; running, stopped or finished) and redraw its fitness.png."""
    with reported_on_the_command_line():
        run = RunDir(run_dir)
        if is_multirun(run_dir):
            raise GPError(
                f"{run_dir} is a gp multirun directory: its report is {run_dir / 'report.md'}; "
                f"gp report takes one of its runs, e.g. {run_dir / 'run-000'}"
            )
        if is_coevolution_run(run_dir):
            coevolution = CoRunDir(run_dir)
            for line in coevolution_lines(coevolution):
                write_stdout(f"{line}\n")
            coevolution.redraw_fitness(coevolution.params().population)
            write_stdout(f"redrew {run_dir / 'fitness.png'}\n")
            return
        if not run.params_file.is_file():
            raise GPError(f"{run_dir} is not a run directory: it has no params.toml")
        for line in state_lines(run):
            write_stdout(f"{line}\n")
        run.redraw_fitness(run.params().total_population)
        write_stdout(f"redrew {run.path / 'fitness.png'}\n")


def state_lines(run: RunDir) -> list[str]:
    """What ``gp report`` prints of ``run``."""
    params = run.params()
    point = checkpoint.load(run.checkpoint)
    rows = _rows(run.csv)
    if len(rows) < point.state.inserted:
        raise GPError(
            f"{run.csv} has {len(rows)} rows, the checkpoint accounts for "
            f"{point.state.inserted}: rows were lost"
        )
    done, total, population = len(rows), params.evaluations, params.total_population
    lines = [f"run {run.path}: {_status(run)}"]
    lines.append(
        f"evaluations {done} of {total} (pseudo-generation {done // population} of "
        f"{-(-total // population)})"
    )
    if rows:
        best, mean = (_number(run.csv, len(rows), rows[-1], key) for key in _COLUMNS)
        lines.append(f"best fitness {best:.6g}, population mean {mean:.6g}")
    if point.state.elapsed > 0:
        rate = point.state.inserted / point.state.elapsed
        lines.append(f"rate {rate:.2f} evaluations/s over {point.state.elapsed:.0f} s")
    failed = run.failure_count()
    lines.append(f"failures {failed} of {done}" + (f" (see {run.failures})" if failed else ""))
    return lines + _diversity(rows, population) + _results(run)


def _status(run: RunDir) -> str:
    return run_status(run.lock, run.summary, "evolve", run.path)


_COLUMNS = ("best_so_far", "population_mean")  # of evolution.csv, that the report reads


def _rows(path: Path) -> list[dict[str, str]]:
    try:
        with open(path, newline="") as handle:
            reader = csv.DictReader(handle)
            rows = list(reader)
            header = reader.fieldnames or []
    except OSError as exc:
        raise GPError(f"cannot read {path}: {exc.strerror}") from None
    missing = [name for name in _COLUMNS if name not in header]
    if missing:
        raise GPError(
            f"{path}: expected the columns {', '.join(_COLUMNS)}, got "
            f"{', '.join(header) or 'no header'}"
        )
    return rows


def _number(path: Path, row: int, values: dict[str, str], key: str) -> float:
    try:
        return float(values[key])
    except (TypeError, ValueError):
        raise GPError(f"{path} row {row}: {key} expected a number, got {values[key]!r}") from None


def _diversity(rows: list[dict[str, str]], population: int) -> list[str]:
    """Its distinct programs, novel children and flights, and whether it converged; nothing
    for a run older than the diversity columns."""
    seen = diversity.read(rows, population)
    if seen is None:
        return []
    share = seen.novel_share()
    novel = (
        f"novel children {_percent(share[-1])} over the last "
        f"{min(len(share), population)} evaluations"
        if len(share)
        else "no children bred yet"
    )
    lines = [
        f"diversity: {seen.distinct[-1]} distinct programs in the population (of {population}), "
        f"{novel}; {seen.flew.sum()} of {len(rows)} evaluations flew"
    ]
    point = seen.converged()
    if point is None:
        return lines + ["not converged"]
    return lines + [
        f"converged at evaluation {point.evaluation} (pseudo-generation "
        f"{point.evaluation // population}): novel children below "
        f"{_percent(diversity.THRESHOLD)} from there on, {point.distinct} distinct programs"
    ]


def _percent(share: float) -> str:
    """``share`` in percent: whole above 10 %, else to a tenth rounded down, so that a share
    below the threshold of convergence never reads as 5 %."""
    value = round(100 * share) if share >= 0.1 else math.floor(1000 * share + 1e-9) / 10
    return f"{value:g} %"


def _results(run: RunDir) -> list[str]:
    """A finished run's figures on fresh trials, as gp evolve printed them at its end: its
    best of run validated, and its champion (the run's result)."""
    if not run.summary.is_file():
        return []
    try:
        summary = json.loads(run.summary.read_text())
    except (OSError, ValueError) as exc:
        raise GPError(f"cannot read {run.summary}: {exc}") from None
    if not isinstance(summary, dict):
        raise GPError(f"{run.summary}: expected a JSON object, got {type(summary).__name__}")
    lines = (validation_line(summary), champion_line(summary))
    return [line for line in lines if line is not None]
