"""What a finished run (or multirun) tells its user last: the files it wrote, the commands
that look at them next, and why the best of run's figure is not what the program flies;
and which command goes on with a directory given to another's ``--resume``."""

from __future__ import annotations

import shlex
from pathlib import Path
from typing import Any

from gp.errors import GPError
from gp.evaluation.individual import evaluation_args
from gp.evaluation.programs import command_name
from gp.params import Params
from gp.run.coevolve_dir import is_coevolution_run
from gp.run.lock import DirectoryLock
from gp.run.rundir import is_multirun

RUN_FILES = (
    "evolution.csv", "best.sexpr", "best.py", "champion.sexpr", "champion.py",
    "champions.csv", "front.csv", "front.png", "summary.json", "fitness.png",
    "failures.log", "checkpoint.json",
)  # fmt: skip
MULTIRUN_FILES = (
    "runs.csv", "aggregate.json", "report.md", "progress.png", "best.sexpr", "best.py",
    "champion.sexpr", "champion.py",
)  # fmt: skip


def files_line(path: Path, names: tuple[str, ...] = RUN_FILES, also: str = "") -> str:
    """``wrote in PATH: a, b, …`` for those of ``names`` that are there."""
    there = [name for name in names if (path / name).is_file()]
    return f"wrote in {path}: {', '.join(there)}{also}"


def luck_line(summary: dict[str, Any]) -> str | None:
    """Why the validated figure is not the in-run best's: the best of many noisy
    evaluations is chosen for its luck too (docs/model.md §9). None without a validation."""
    best, validated = summary.get("best_fitness"), summary.get("validated_fitness")
    if validated is None or not best:
        return None
    return (
        f"in the run the best flew {best:.6g} on {summary['trials']} trials, on "
        f"{summary['validation_trials']} fresh trials {validated:.6g} "
        f"({validated / best:.2f}x): the lowest of {summary['evaluations']} noisy evaluations "
        "is partly luck; the fresh trials' figure is what the program flies"
    )


def next_commands(path: Path, summary: dict[str, Any], params: Params) -> list[str]:
    """The commands that show a finished run: its report, a picture of its champion (else
    its best) flying the run's simulation, and a comparison with the thesis's hand-coded
    controller."""
    flown = path / ("champion.py" if (path / "champion.py").is_file() else "best.py")
    gp = command_name("gp")  # as the user types it (.venv/bin/gp, not activated)
    picture = [*evaluation_args(flown, params, params.seed, None), "--render"]
    where = f"{summary['map']}:{summary['vehicles']}"
    return [
        shlex.join([gp, "report", str(path)]),
        shlex.join([command_name("simulate"), *picture, str(flown.with_suffix(".png"))]),
        shlex.join([gp, "compare", str(path), "handcoded", "--config", where, "--out",
                    f"{path}-vs-handcoded"]),
    ]  # fmt: skip


def closing_lines(path: Path, summary: dict[str, Any], params: Params) -> list[str]:
    """A finished run's last lines on stderr: its files and the next commands."""
    also = "; individuals/ holds every evaluation's files"
    commands = next_commands(path, summary, params)
    return [files_line(path, RUN_FILES, also), "next:", *(f"  {c}" for c in commands)]


def multirun_lines(path: Path, result: dict[str, Any], where: str) -> list[str]:
    """A finished multirun's last lines on stderr: the in-run bests beside the figure the
    runs are judged by, its files and the next commands (``where``: MAP:VEHICLES)."""
    lines = []
    if result["judged_by"] != "best_fitness":
        in_run = result["best_of_run_fitness"]["mean"]
        lines.append(f"the runs' in-run bests: mean {in_run:.6g} (each the luckiest of its run)")
    lines.append(files_line(path, MULTIRUN_FILES, "; run-RRR/ holds each run"))
    flown = path / ("champion.py" if (path / "champion.py").is_file() else "best.py")
    compare = [command_name("gp"), "compare", str(flown), "handcoded", "--config", where, "--out",
               f"{path}-vs-handcoded"]  # fmt: skip
    commands = [
        ["cat", str(path / "report.md")],
        [command_name("gp"), "report", str(path / "run-000")],
        compare,
    ]
    return [*lines, "next:", *(f"  {shlex.join(c)}" for c in commands)]


def run_status(lock: DirectoryLock, summary: Path, command: str, path: Path) -> str:
    """Running (by whom), finished, or stopped and the ``gp COMMAND --resume`` that goes on."""
    holder = lock.holder()
    if holder is not None:
        return f"running (process {holder})"
    if summary.is_file():
        return "finished"
    return f"stopped; go on with: {command_name('gp')} {command} --resume {path}"


# the directories a `gp COMMAND --resume` goes on with, by COMMAND
RESUMED = {
    "evolve": "a gp evolve run",
    "coevolve": "a coevolution run (gp coevolve's)",
    "multirun": "a gp multirun directory",
}


def resumed_by(path: Path) -> str | None:
    """The command of RESUMED whose ``--resume`` goes on with the directory ``path``, by
    what is in it; None for a directory of none of them."""
    if is_multirun(path):  # before the others: it has a params.toml too
        return "multirun"
    if is_coevolution_run(path):
        return "coevolve"
    if (path / "params.toml").is_file() and (path / "checkpoint.json").is_file():
        return "evolve"
    return None


def check_resumed_by(path: Path, command: str) -> None:
    """GPError if ``path`` is a directory that another command of RESUMED than ``command``
    goes on with, naming that command (its own checks would tell of a missing or foreign
    checkpoint)."""
    kind = resumed_by(path)
    if kind is not None and kind != command:
        raise GPError(
            f"{path} is {RESUMED[kind]}, not {RESUMED[command]}: go on with it with "
            f"{command_name('gp')} {kind} --resume {path}"
        )
