"""The parameter options of ``gp evolve``, reusable by other ``gp`` subcommands, and
``gp coevolve``'s (its presets and help its own).

>>> @click.command()
... @evolve_options
... def multirun(**options): params = params_from_options(options)
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from gp.errors import GPError
from gp.params import Params, build, preset_names
from gp.params_check import coevolution_problems
from primitives.click_types import Seconds
from primitives.settings import parse_settings


def quiet_option(command: Callable) -> Callable:
    """``--quiet``, for the long-running commands."""
    return click.option(
        "--quiet", is_flag=True, help="Nothing on stderr but errors (no progress, no cluster line)."
    )(command)


def stderr_lines(quiet: bool) -> Callable[[str], None]:
    """Lines on stderr wherever it goes (a terminal, a log), unless --quiet."""
    return (lambda _: None) if quiet else (lambda line: click.echo(line, err=True))


# Options that map one to one onto a Params field: the name, its type and gp evolve's help
# (gp multirun's too), then gp coevolve's where it differs (its parameters count both sides).
_FIELD_OPTIONS: list[tuple[str, Any, str, str | None]] = [
    ("--population", click.IntRange(min=2), "Population size (default 350).",
     "Each side's population size (default 350)."),
    ("--evaluations", click.IntRange(min=2),
     "Evaluations in all, the initial population included (2100).",
     "Evaluations of both sides together, both initial populations included (2100; at "
     "least 2 × the population)."),
    ("--trials", click.IntRange(min=1), "Simulation trials per evaluation (5).",
     "Simulation trials per encounter (5)."),
    ("--map", None, "Map name or path, passed to simulate (baseline).",
     "A guard map's name or path, passed to simulate (e.g. guard; the default, baseline, "
     "is none)."),
    ("--seed", click.IntRange(min=0), "Run seed (default 4357).", None),
    ("--workers", click.IntRange(min=0),
     "Parallel evaluations (0, the default: one per core; with --cluster, the cluster's "
     "evaluations in flight).", None),
    ("--breed-ahead", click.IntRange(min=1),
     "Children bred before earlier ones return (4; 1: pure steady state).",
     "Children bred before earlier ones return: a coevolution takes only 1, one child at "
     "a time (the default 4 is gp evolve's)."),
    ("--timeout", Seconds(min=0, min_open=True),
     "Seconds one convert or simulate call may take (300).", None),
    ("--pipeline", click.Choice(["serve", "process"]),
     "Long-lived servers, or one process per call (the thesis's pipeline).", None),
]  # fmt: skip
FIELDS = (
    "population", "evaluations", "trials", "map", "seed", "workers", "breed_ahead", "timeout",
    "pipeline",
)  # fmt: skip
# the command whose presets each command's refuses, by whether it coevolves
_OTHERS = {False: "gp coevolve", True: "gp evolve and gp multirun"}


class _Presets(click.Choice):
    """The presets of one kind of run (gp.params.preset_names): a preset of the other kind
    is refused naming the commands that take it."""

    def __init__(self, coevolution: bool) -> None:
        super().__init__(preset_names(coevolution))
        self.others, self.taken_by = preset_names(not coevolution), _OTHERS[coevolution]

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if value in self.others:
            self.fail(
                f"{value!r} is a preset of {self.taken_by}: expected one of "
                f"{', '.join(map(str, self.choices))}",
                param,
                ctx,
            )
        return super().convert(value, param, ctx)


def _file_options(coevolution: bool) -> list[Callable]:
    return [
        click.option("--preset", type=_Presets(coevolution), help="A shipped parameter set."),
        click.option(
            "--params",
            "params_file",
            type=click.Path(exists=True, dir_okay=False, path_type=Path),
            help="A TOML parameter file (flat key = value), over the preset.",
        ),
        click.option(
            "--set",
            "settings",
            multiple=True,
            metavar="NAME=VALUE",
            help="Any parameter, typed as the parameter is, over everything else; repeatable.",
        ),
    ]


def _field_options(coevolution: bool) -> list[Callable]:
    options = []
    for flag, kind, evolve_help, coevolve_help in _FIELD_OPTIONS:
        shown = coevolve_help if coevolution and coevolve_help is not None else evolve_help
        options.append(click.option(flag, type=kind, help=shown))
    return options


def evolve_options(command: Callable) -> Callable:
    """Add the parameter options of a run of one swarm (gp evolve's, gp multirun's); the
    command receives them as keyword arguments."""
    for option in reversed(_file_options(False) + _field_options(False)):
        command = option(command)
    return command


def coevolve_options(command: Callable) -> Callable:
    """Add gp coevolve's parameter options: gp evolve's, its presets and help its own."""
    for option in reversed(_file_options(True) + _field_options(True)):
        command = option(command)
    return command


def params_from_options(options: dict[str, Any], coevolution: bool = False) -> Params:
    """The Params the options give: defaults < --preset < --params < options < --set;
    ``coevolution``: gp coevolve's checks first (its bounds are above a run of one swarm's)."""
    fields = {name: options.get(name) for name in FIELDS}
    fields.update(parse_settings(options.get("settings") or (), Params, GPError))
    preset, params_file = options.get("preset"), options.get("params_file")
    if not coevolution:
        return build(preset, params_file, fields)
    what = "bad parameters for gp coevolve"
    return build(preset, params_file, fields, coevolution_problems, what)


def run_name(options: dict[str, Any]) -> str:
    """What a run is named after: its preset, else its parameter file's stem, else "run"."""
    params_file = options.get("params_file")
    return options.get("preset") or (params_file.stem if params_file else "run")


def given_options(options: dict[str, Any]) -> list[str]:
    """Names of the parameter options actually given (for refusing them on --resume)."""
    names = [name for name in (*FIELDS, "preset", "params_file") if options.get(name) is not None]
    return names + (["set"] if options.get("settings") else [])


def resume_changes(
    out: Path | None, options: dict[str, Any], changeable: tuple[str, ...]
) -> dict[str, Any]:
    """The options a ``--resume`` goes on with: only those in ``changeable``, and no --out."""
    if out is not None:
        raise GPError("--resume takes the run directory itself; do not give --out too")
    given = given_options(options)
    refused = [name for name in given if name not in changeable]
    if refused:
        option = "--" + refused[0].removesuffix("_file").replace("_", "-")
        raise GPError(
            f"--resume keeps the run's parameters in params.toml; it cannot take {option}"
        )
    return {name: options[name] for name in given}
