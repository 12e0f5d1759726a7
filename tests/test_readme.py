"""The README's gp examples work in the order printed: every run directory a later command
names was made by an earlier one (the compare example named runs/thesis-test5 while gp
evolve had written runs/thesis-test5-4357)."""

import re
import shlex
from pathlib import Path

from gp.params import Params

README = Path(__file__).resolve().parents[1] / "README.md"


def gp_commands() -> list[list[str]]:
    lines = [line.split("#")[0] for line in README.read_text().splitlines()]
    return [shlex.split(line)[1:] for line in lines if line.startswith(".venv/bin/gp ")]


def option(args: list[str], name: str) -> str | None:
    return args[args.index(name) + 1] if name in args else None


def made_by(args: list[str]) -> str | None:
    """The run directory an evolve, coevolve or multirun command writes (None for the
    others)."""
    if args[0] not in ("evolve", "coevolve", "multirun") or "--resume" in args or (
            "--dry-run" in args):  # fmt: skip
        return None
    preset, seed = option(args, "--preset"), option(args, "--seed") or str(Params().seed)
    prefix = "multi-" if args[0] == "multirun" else ""
    return option(args, "--out") or f"runs/{prefix}{preset}-{seed}"


def named_runs(args: list[str]) -> list[str]:
    """The run directories a command reads: resumed, reported, compared."""
    if args[0] == "compare":
        return [a for a in args[1:] if re.fullmatch(r"runs/[\w.-]+", a) and a != option(
            args, "--out")]  # fmt: skip
    if args[0] == "report":
        return [args[1]]
    return [option(args, "--resume")] if "--resume" in args else []


def test_every_run_directory_a_command_names_was_made_earlier():
    made: set[str] = set()
    commands = gp_commands()
    assert len(commands) > 5
    for args in commands:
        for run in named_runs(args):
            assert run in made, f"gp {shlex.join(args)} names {run}, which no command made"
        if (out := made_by(args)) is not None:
            made.add(out)
