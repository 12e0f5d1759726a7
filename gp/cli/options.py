"""The parameter options of ``gp evolve``, reusable by other ``gp`` subcommands.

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


# Options that map one to one onto a Params field.
_FIELD_OPTIONS = [
    click.option("--population", type=click.IntRange(min=2), help="Population size (default 350)."),
    click.option(
        "--evaluations",
        type=click.IntRange(min=2),
        help="Evaluations in all, the initial population included (2100).",
    ),
    click.option(
        "--trials", type=click.IntRange(min=1), help="Simulation trials per evaluation (5)."
    ),
    click.option("--map", "map", help="Map name or path, passed to simulate (baseline)."),
    click.option("--seed", type=click.IntRange(min=0), help="Run seed (default 4357)."),
    click.option(
        "--workers", type=click.IntRange(min=0), help="Parallel evaluations [default: cores]."
    ),
    click.option(
        "--breed-ahead",
        type=click.IntRange(min=1),
        help="Children bred before earlier ones return (4; 1: pure steady state).",
    ),
    click.option(
        "--timeout",
        type=Seconds(min=0, min_open=True),
        help="Seconds one convert or simulate call may take (300).",
    ),
    click.option(
        "--pipeline",
        type=click.Choice(["serve", "process"]),
        help="Long-lived servers, or one process per call (the thesis's pipeline).",
    ),
]
FIELDS = (
    "population", "evaluations", "trials", "map", "seed", "workers", "breed_ahead", "timeout",
    "pipeline",
)  # fmt: skip

_FILE_OPTIONS = [
    click.option("--preset", type=click.Choice(preset_names()), help="A shipped parameter set."),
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


def evolve_options(command: Callable) -> Callable:
    """Add the parameter options; the command receives them as keyword arguments."""
    for option in reversed(_FILE_OPTIONS + _FIELD_OPTIONS):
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
