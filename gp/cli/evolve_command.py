"""``gp evolve``: one GP run, new or resumed, on the command line."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from gp.cli.options import (
    evolve_options,
    params_from_options,
    quiet_option,
    resume_changes,
    run_name,
    stderr_lines,
)
from gp.cluster.client import cluster_option, open_cluster, parse_address, with_cluster_workers
from gp.engine.population import State
from gp.errors import reported_on_the_command_line, terminate_as_interrupt
from gp.evaluation.preflight import check_simulation, describe, kernels_cached
from gp.evaluation.programs import command_name
from gp.evaluation.warm_up import compile_kernels
from gp.params import Params, to_toml
from gp.run.checkpoint import SPEED_ONLY
from gp.run.finish import champion_line, validation_line
from gp.run.guide import check_resumed_by, closing_lines, luck_line
from gp.run.rundir import RunDir
from gp.run.runner import EXTENSIBLE, execute, new_run, reopen_run, resumed_params
from primitives.lifeline import watch_parent
from primitives.streams import write_stdout

CHANGEABLE = (*SPEED_ONLY, *EXTENSIBLE)  # options --resume takes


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
    help="Go on with the run in this directory, killed or not; with a larger --evaluations, "
    "extend a finished run.",
)
@click.option("--force", is_flag=True, help="Replace an existing run directory.")
@click.option("--dry-run", is_flag=True, help="Print the resolved parameters and exit.")
@quiet_option
@cluster_option
def evolve(
    out: Path | None,
    resume: Path | None,
    force: bool,
    dry_run: bool,
    quiet: bool,
    cluster: str | None,
    **options: Any,
) -> None:
    """Evolve a controller: every individual is converted and simulated by the real programs.

    \b
    Example:  gp evolve --preset quick --out runs/quick
    """
    watch_parent()  # started by gp multirun: dies with it
    run_dir = None
    try:
        with reported_on_the_command_line(), terminate_as_interrupt():
            if cluster is not None:
                parse_address(cluster)  # a mistyped address is refused before any work
            if resume is not None:
                check_resumed_by(resume, "evolve")
            if dry_run:
                write_stdout(_dry_run(resume, out, options))
                return
            fresh = _fresh_params(options, say=stderr_lines(quiet)) if resume is None else None
            with open_cluster(cluster, show=not quiet) as shared:
                if resume is not None:
                    run_dir, params, state = _reopen(resume, out, options)
                    if not kernels_cached(describe(params)):
                        compile_kernels(params, stderr_lines(quiet))
                    params = with_cluster_workers(params, shared)
                else:
                    assert fresh is not None
                    params = with_cluster_workers(fresh, shared)
                    run_dir, state = new_run(
                        out or _default_out(options, params.seed), params, force
                    )
                summary = execute(run_dir, params, state, show_progress=not quiet, cluster=shared)
            _report(summary, run_dir)
            for line in [] if quiet else closing_lines(run_dir.path, summary, params):
                click.echo(line, err=True)
    except KeyboardInterrupt:
        where = (
            f"; go on with: {command_name('gp')} evolve --resume {run_dir.path}" if run_dir else ""
        )
        raise click.ClickException(f"interrupted{where}") from None


def _report(summary: dict[str, Any], run_dir: RunDir) -> None:
    failed, total = summary["failures"], summary["evaluations"]
    write_stdout(
        f"best fitness {summary['best_fitness']:.6g} at evaluation {summary['best_evaluation']} "
        f"(depth {summary['best_depth']}, size {summary['best_size']}, "
        f"seed {summary['best_seed']}) in {run_dir.path}; {failed} of {total} evaluations "
        f"failed{_saved(summary)}\n"
    )
    if (validated := validation_line(summary)) is not None:
        write_stdout(validated + "\n")
    if (luck := luck_line(summary)) is not None:
        write_stdout(luck + "\n")
    elif summary.get("validation_failure"):
        click.echo(f"validation failed: {summary['validation_failure']}", err=True)
    if (champion := champion_line(summary)) is not None:
        write_stdout(champion + "\n")
    elif summary.get("champion_skipped"):  # asked for: a result, not an error
        write_stdout(f"no champion: {summary['champion_skipped']}\n")
    elif summary.get("champion_failure"):
        click.echo(f"champion not chosen: {summary['champion_failure']}", err=True)


def _saved(summary: dict[str, Any]) -> str:
    saved = summary.get("flights_saved", 0)
    return f", {saved} took their fitness without flying (copies, or memory)" if saved else ""


def _fresh_params(options: dict[str, Any], say: Callable[[str], None] | None = None) -> Params:
    """A new run's parameters, checked by simulate itself; ``say``: have simulate compile
    its kernels first if they are not cached (else a dry run), telling ``say``."""
    params = params_from_options(options)
    if not kernels_cached(check_simulation(params)) and say is not None:
        compile_kernels(params, say)
    return params


def _dry_run(resume: Path | None, out: Path | None, options: dict[str, Any]) -> str:
    """The parameters the run would have, as params.toml, max_speed as it will be flown."""
    if resume is None:
        params = params_from_options(options)
        described = check_simulation(params)
    else:  # reopening checks a resumed run, not its dry run (say, a map file gone)
        changes = _resume_changes(out, options)
        params = resumed_params(resume, RunDir(resume).params(), changes)
        described = describe(params)
    return _flown_toml(params, described)


def _flown_toml(params: Params, described: dict[str, Any]) -> str:
    """``params`` as TOML, a max_speed of 0 (the simulator's default) shown as the speed
    simulate --describe says it flies (gp does not import the simulator: it asks it);
    left at 0 if simulate did not say."""
    if params.max_speed != 0:
        return to_toml(params)
    speed = described.get("config", {}).get("max_speed")
    if not isinstance(speed, int | float):
        return to_toml(params, {"max_speed": "0: the simulator's default"})
    flown = params.replace(max_speed=float(speed))
    return to_toml(flown, {"max_speed": "the simulator's default; 0.0 in params.toml"})


def _reopen(
    resume: Path, out: Path | None, options: dict[str, Any]
) -> tuple[RunDir, Params, State]:
    return reopen_run(resume, _resume_changes(out, options))


def _resume_changes(out: Path | None, options: dict[str, Any]) -> dict[str, Any]:
    return resume_changes(out, options, CHANGEABLE)


def _default_out(options: dict[str, Any], seed: int) -> Path:
    return Path("runs") / f"{run_name(options)}-{seed}"
