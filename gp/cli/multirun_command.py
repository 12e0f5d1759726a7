"""``gp multirun``: R independent ``gp evolve`` runs in parallel, and their aggregate."""

from __future__ import annotations

import json
import sys
import tomllib
from pathlib import Path
from typing import Any

import click

from gp.cli.options import (
    evolve_options,
    given_options,
    params_from_options,
    quiet_option,
    run_name,
    stderr_lines,
)
from gp.cluster.client import cluster_option, open_cluster, parse_address
from gp.errors import GPError, reported_on_the_command_line, terminate_as_interrupt
from gp.evaluation.preflight import check_simulation, kernels_cached
from gp.evaluation.programs import command_name
from gp.evaluation.warm_up import compile_kernels
from gp.experiments.multirun import multirun as run_many
from gp.experiments.multirun_aggregate import TITLES
from gp.params import Params, to_toml
from gp.run.guide import check_resumed_by, multirun_lines
from gp.run.outdir import claim
from gp.run.rundir import MULTIRUN_PLAN, is_multirun
from primitives.lifeline import watch_parent
from primitives.streams import write_stdout
from primitives.workers import worker_count

MARKER = ".multirun"  # written by claim as soon as the directory is ours (gp.run.outdir)


@click.command("multirun")
@click.option("--runs", type=click.IntRange(min=1), help="Independent runs (seeds SEED + r).")
@evolve_options
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    help="Multirun directory [default: runs/multi-NAME-SEED].",
)
@click.option(
    "--resume",
    type=click.Path(exists=True, file_okay=False, path_type=Path),
    help="Go on with the multirun in this directory: finished runs are kept.",
)
@click.option("--force", is_flag=True, help="Replace an existing multirun directory.")
@quiet_option
@cluster_option
def multirun(
    runs: int | None,
    out: Path | None,
    resume: Path | None,
    force: bool,
    quiet: bool,
    cluster: str | None,
    **options: Any,
) -> None:
    """Make RUNS independent gp evolve runs (run r has seed SEED + r, run 0 is the run
    `gp evolve --seed SEED` makes), up to --workers at once, each a run directory
    run-RRR/ of the multirun directory; then aggregate them: runs.csv, aggregate.json,
    report.md, progress.png (best so far against evaluations, every run and the mean) and
    the best of all runs as best.sexpr and best.py. A run is judged by its champion's
    fitness when every run has one, else by its best's validated fitness, else by its
    in-run best; the report says which, and judged by champions the best of all is the
    best run's champion. The runs stop with the multirun (Ctrl-C, SIGTERM, or a kill);
    --resume goes on with them.

    \b
    Example:  gp multirun --runs 4 --preset quick --out runs/quick-x4
    """
    watch_parent()
    multidir = None
    try:
        with reported_on_the_command_line(), terminate_as_interrupt():
            if cluster is not None:
                parse_address(cluster)  # a typo found before --out is made
            multidir, params_toml, seed, count = _setup(runs, out, resume, options, quiet)
            resuming = resume is not None
            mine = "multirun directory", MARKER, is_multirun, force, resuming, True
            with claim(multidir, *mine):
                result = _run(multidir, params_toml, seed, count, options, quiet, cluster)
    except KeyboardInterrupt:
        where = (
            f"; go on with: {command_name('gp')} multirun --resume {multidir}" if multidir else ""
        )
        raise click.ClickException(f"interrupted: the runs were stopped{where}") from None
    spread = result["judged_fitness"]
    write_stdout(
        f"{result['runs']} runs, judged by {TITLES[result['judged_by']]}: mean "
        f"{spread['mean']:.6g}, best {spread['min']:.6g} (run {result['best_run']['run']}) in "
        f"{multidir}; {result['failures']} of {result['evaluations']} evaluations failed\n"
    )
    world = tomllib.loads(params_toml)
    where = f"{world.get('map', Params.map)}:{world.get('vehicles', Params.vehicles)}"
    for line in [] if quiet else multirun_lines(multidir, result, where):
        click.echo(line, err=True)


def _run(
    multidir: Path,
    params_toml: str,
    seed: int,
    count: int,
    options: dict[str, Any],
    quiet: bool,
    cluster: str | None,
) -> dict[str, Any]:
    """The runs, on the cluster (``local:N`` started here, for all of them) or locally."""
    progress = None if quiet else sys.stderr
    with open_cluster(cluster, show=not quiet) as shared:
        workers = options.get("workers") or (shared.in_flight() if shared else worker_count())
        address = shared.address if shared else None
        return run_many(multidir, params_toml, seed, count, workers, progress, address)


def _setup(
    runs: int | None, out: Path | None, resume: Path | None, options: dict[str, Any], quiet: bool
) -> tuple[Path, str, int, int]:
    if resume is not None:
        refused = [n for n in given_options(options) if n != "workers"]
        if out is not None or runs is not None or refused:
            raise GPError("--resume keeps the multirun's parameters; give only --workers")
        return (resume, *_reopen(resume))
    if runs is None:
        raise GPError("--runs is required (or --resume DIR)")
    params = params_from_options(options)
    if not kernels_cached(check_simulation(params)):  # once here, not in every run at once
        compile_kernels(params, stderr_lines(quiet))
    multidir = out or Path("runs") / f"multi-{run_name(options)}-{params.seed}"
    return multidir, to_toml(params), params.seed, runs


def _reopen(multidir: Path) -> tuple[str, int, int]:
    """The multirun's parameters, base seed and runs; GPError naming the command that goes
    on with a directory of another kind."""
    check_resumed_by(multidir, "multirun")
    if not is_multirun(multidir):
        raise GPError(
            f"{multidir} is not a multirun directory: expected its plan {MULTIRUN_PLAN} in it "
            "(gp multirun writes it when it starts), got none"
        )
    try:
        plan = json.loads((multidir / MULTIRUN_PLAN).read_text())
        return (multidir / "params.toml").read_text(), int(plan["base_seed"]), int(plan["runs"])
    except OSError as exc:
        raise GPError(f"cannot read {exc.filename}: {exc.strerror or exc}") from None
    except (ValueError, KeyError, TypeError) as exc:
        what = f"no field {exc}" if isinstance(exc, KeyError) else str(exc)
        raise GPError(f"{multidir / MULTIRUN_PLAN}: unreadable plan: {what}") from None
