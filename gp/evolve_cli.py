"""``gp evolve``: one GP run, new or resumed, on the command line."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from gp.cli_options import evolve_options, given_options, params_from_options, run_name
from gp.errors import GPError, reported_on_the_command_line
from gp.evolve import execute, new_run, reopen_run
from gp.params import Params
from gp.rundir import RunDir
from gp.steady_state import State


@click.command()
@evolve_options
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    help="Run directory [default: runs/NAME-SEED, NAME the preset or parameter file].",
)
@click.option(
    "--resume",
    type=click.Path(exists=True, file_okay=False, path_type=Path),
    help="Go on with the run in this directory, killed or not.",
)
@click.option("--force", is_flag=True, help="Replace an existing run directory.")
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
def evolve(out: Path | None, resume: Path | None, force: bool, quiet: bool, **options: Any) -> None:
    """Evolve a controller: every individual is converted and simulated by the real programs.

    \b
    Example:  gp evolve --preset quick --out runs/quick
    """
    run_dir = None
    try:
        with reported_on_the_command_line():
            if resume is not None:
                run_dir, params, state = _reopen(resume, out, options)
            else:
                params = params_from_options(options)
                run_dir, state = new_run(out or _default_out(options, params.seed), params, force)
            summary = execute(run_dir, params, state, show_progress=not quiet)
    except KeyboardInterrupt:
        where = f"; go on with: gp evolve --resume {run_dir.path}" if run_dir else ""
        raise click.ClickException(f"interrupted{where}") from None
    click.echo(
        f"best fitness {summary['best_fitness']:.6g} at evaluation {summary['best_evaluation']} "
        f"(depth {summary['best_depth']}, size {summary['best_size']}, "
        f"seed {summary['best_seed']}) in {run_dir.path}"
    )


def _reopen(
    resume: Path, out: Path | None, options: dict[str, Any]
) -> tuple[RunDir, Params, State]:
    if out is not None:
        raise GPError("--resume takes the run directory itself; do not give --out too")
    given = given_options(options)
    changes = {name: options[name] for name in given if name in ("workers", "timeout", "pipeline")}
    refused = [name for name in given if name not in changes]
    if refused:
        option = "--" + refused[0].removesuffix("_file").replace("_", "-")
        raise GPError(
            f"--resume keeps the run's parameters in params.toml; it cannot take {option}"
        )
    return reopen_run(resume, changes)


def _default_out(options: dict[str, Any], seed: int) -> Path:
    return Path("runs") / f"{run_name(options)}-{seed}"
