"""``gp coevolve``: raiders and guards coevolving on a guard mission (docs/model.md §9,
Coevolution), new or resumed."""

from __future__ import annotations

import shlex
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from gp.cli.options import (
    coevolve_options,
    params_from_options,
    quiet_option,
    resume_changes,
    run_name,
    stderr_lines,
)
from gp.cluster.client import cluster_option, open_cluster, parse_address, with_cluster_workers
from gp.errors import GPError, reported_on_the_command_line, terminate_as_interrupt
from gp.evaluation.preflight import check_simulation, describe, kernels_cached
from gp.evaluation.programs import command_name
from gp.evaluation.warm_up import compile_kernels
from gp.params import Params
from gp.params_check import coevolution_problems
from gp.run.checkpoint import SPEED_ONLY
from gp.run.coevolve import execute, new_run, reopen_run
from gp.run.coevolve_dir import CoRunDir
from gp.run.guide import check_resumed_by
from primitives.lifeline import watch_parent
from primitives.streams import write_stdout


@click.command()
@coevolve_options
@click.option("--out", type=click.Path(path_type=Path),
              help="Run directory [default: runs/NAME-SEED, NAME the preset or file].")  # fmt: skip
@click.option(
    "--resume",
    type=click.Path(exists=True, file_okay=False, path_type=Path),
    help="Go on with the coevolution run in this directory.",
)
@click.option("--force", is_flag=True, help="Replace an existing run directory.")
@quiet_option
@cluster_option
def coevolve(
    out: Path | None,
    resume: Path | None,
    force: bool,
    quiet: bool,
    cluster: str | None,
    **options: Any,
) -> None:
    """Coevolve raiders and guards: two populations, each child flown against the other's
    (on a Dask cluster with --cluster, the same run).

    \b
    Example:  gp coevolve --preset coevo-quick --out runs/coevo-quick
    """
    watch_parent()
    run_dir: CoRunDir | None = None
    try:
        with reported_on_the_command_line(), terminate_as_interrupt():
            if cluster is not None:
                parse_address(cluster)  # a mistyped address is refused before any work
            if resume is not None:  # its checks refuse before a cluster is started
                check_resumed_by(resume, "coevolve")
                changes = resume_changes(out, options, SPEED_ONLY)
                run_dir, params, state = reopen_run(resume, changes)
                if not kernels_cached(describe(params)):  # as a new run does, untimed
                    compile_kernels(params, stderr_lines(quiet))
            else:
                chosen = params_from_options(options, coevolution=True)
                params = checked_params(chosen, stderr_lines(quiet))
            try:
                with open_cluster(cluster, show=not quiet) as shared:
                    params = with_cluster_workers(params, shared)
                    if run_dir is None:
                        path = out or Path("runs") / f"{run_name(options)}-{params.seed}"
                        run_dir, state = new_run(path, params, force)
                    summary = execute(
                        run_dir, params, state, show_progress=not quiet, cluster=shared
                    )
            except BaseException:
                if run_dir is not None:
                    run_dir.release()  # a cluster that could not start: the lock too
                raise
            write_stdout(result_lines(run_dir.path, summary, params))
    except KeyboardInterrupt:
        go_on = f"{command_name('gp')} coevolve --resume {run_dir.path}" if run_dir else ""
        where = f"; go on with: {go_on}" if go_on else ""
        raise click.ClickException(f"interrupted{where}") from None


def checked_params(params: Params, say: Callable[[str], None] | None = None) -> Params:
    """``params`` if a coevolution can run them, refused before anything flies: the
    engine's own bounds, then coevolution's, then simulate's judgement of an encounter
    (which must be on a guard mission); simulate's kernels compiled first if needed."""
    for problem in coevolution_problems(vars(params)):
        raise GPError(f"bad parameters for gp coevolve: {problem}")
    described = check_simulation(params, coevolution=True)
    if say is not None and not kernels_cached(described):
        compile_kernels(params, say)
    return params


def result_lines(path: Path, summary: dict[str, Any], params: Params) -> str:
    """What a finished run prints: each side's champion and how to fly the two."""
    lines = []
    for name, side in summary["sides"].items():
        lines.append(
            f"{name}: champion of generation {side['champion_generation']} (evaluation "
            f"{side['champion_evaluation']}), mean fitness {side['champion_master_fitness']:.6g} "
            f"over the master tournament; {side['failures']} of {side['evaluations']} "
            "evaluations failed"
        )
    module = path / "champion.py"
    roles = "roles=" + ",".join(map(str, params.roles))
    fly = [command_name("simulate"), str(module), "--map", params.map, "--set", roles]
    lines.append(f"in {path}: fly both champions with: {command_name('convert')} "
                 f"{path / 'champion.sexpr'} -o {module} && {shlex.join(fly)}")  # fmt: skip
    return "\n".join(lines) + "\n"
