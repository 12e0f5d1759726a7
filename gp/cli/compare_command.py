"""``gp compare``: fly controllers on configurations and write the comparison's report."""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path

import click

from gp.cluster.client import cluster_option, parse_address
from gp.cluster.simulate import simulator
from gp.errors import GPError, reported_on_the_command_line
from gp.experiments.compare import Comparison, Configuration, run_chunks
from gp.experiments.configurations import (
    MAX_TRIALS,
    Setup,
    check_flights,
    load_configurations,
    parse_inline,
)
from gp.experiments.controllers import (
    controller_labels,
    flown_lines,
    keep_controllers,
    resolve_controllers,
    roles_by_controller,
    run_roles,
    speeds_by_controller,
)
from gp.experiments.report import write_report
from gp.experiments.teams import TEAMS, check_teams, resolve_against, team_numbers
from gp.params_check import MAX_WORKERS
from gp.run.outdir import claim
from primitives.atomic_write import write_atomically
from primitives.click_types import Seconds

MARKER = ".comparison"  # written by claim as soon as --out is ours (gp.run.outdir)


@click.command("compare")
@click.argument("controllers", nargs=-1, required=True)
@click.option(
    "--label",
    "labels",
    multiple=True,
    help="Label of the controllers in order (default: file stem, run directory name).",
)
@click.option(
    "--configs",
    help="Configurations file (TOML), or a shipped name: thesis, the thesis's five "
    "[default: thesis, unless --config is given].",
)
@click.option(
    "--config",
    "inline",
    multiple=True,
    metavar="MAP[:VEHICLES[:TIME]]",
    help="A configuration instead of --configs (repeatable), e.g. baseline:20 or map3:20:260.",
)
@click.option(
    "--trials",
    type=click.IntRange(2, MAX_TRIALS),
    help="Trials per controller and configuration [default: the configurations file's, or 100].",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    help="Trial k uses seed SEED + k [default: the configurations file's, or 0].",
)
@click.option(
    "--max-speed",
    "max_speeds",
    multiple=True,
    metavar="CONTROLLER=V",
    help="Maximum speed of one controller, named as on the command line or by its label "
    "(repeatable); overrides the configurations file.",
)
@click.option(
    "--roles",
    "roles",
    multiple=True,
    metavar="CONTROLLER=N,N,...",
    help="A controller of several trees: the vehicles that fly each (repeatable; a run "
    "directory of several trees brings its own).",
)
@click.option(
    "--opponent",
    metavar="CONTROLLER",
    help="A fixed opponent of a guard mission's two teams (e.g. handcoded-guard): each "
    "CONTROLLER's team flies beside the opponent's other team, a row per team, and the "
    "opponent flies itself, the reference row. Every configuration must be a guard map.",
)
@click.option(
    "--team",
    "teams",
    multiple=True,
    type=click.Choice([*TEAMS, "both"]),
    help="With --opponent: the team of each CONTROLLER judged, raiders (against the "
    "opponent's guards) or guards (against its raiders); repeatable [default: both].",
)
@click.option(
    "--workers", type=click.IntRange(1, MAX_WORKERS), help="Simulators in parallel [cores]."
)
@click.option("--timeout", type=Seconds(min=1, max=1e6), default=900.0, show_default=True,
              help="Seconds one chunk of trials may take.")  # fmt: skip
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("runs/comparison"),
    show_default=True,
    help="Output directory.",
)
@click.option("--force", is_flag=True, help="Replace an existing comparison directory.")
@cluster_option
def compare(
    controllers: tuple[str, ...],
    labels: tuple[str, ...],
    configs: str | None,
    inline: tuple[str, ...],
    trials: int | None,
    seed: int | None,
    max_speeds: tuple[str, ...],
    roles: tuple[str, ...],
    opponent: str | None,
    teams: tuple[str, ...],
    workers: int | None,
    timeout: float,
    out: Path,
    force: bool,
    cluster: str | None,
) -> None:
    """Compare CONTROLLERS (s-expression files, controller modules .py, run directories, or
    the names handcoded, handcoded-unit, handcoded-recon, handcoded-unit-recon and
    handcoded-guard) on configurations of map, swarm size and simulation time.

    A run directory flies its champion (champion.py, else champion.sexpr) when it has one,
    else its best of run (best.py, else best.sexpr); name RUN/best.py to fly the best of
    run of a run with a champion. The report and the command line say which each flew.

    Writes to --out: trials.csv (one row per trial), summary.csv, ttests.csv (every pair
    of controllers: the thesis's Welch test, Mann–Whitney, and, the trials being paired,
    the Wilcoxon signed-rank test by trial), report.md and a bar chart PNG per measure.
    Trial k of every configuration starts from seed SEED + k for every controller, so the
    same seed gives the same report. Controller modules are Python code and are run as such.

    With --opponent, each CONTROLLER (a coevolution run directory, or a controller of two
    teams) is judged team by team against the opponent on fresh trials, e.g.
    gp compare runs/coevo-quick --opponent handcoded-guard --config guard: rows
    coevo-quick-raiders, coevo-quick-guards and handcoded-guard, paired by trial; the
    modules that compose them are written to --out's controllers/.
    """
    with reported_on_the_command_line():
        if cluster is not None:
            parse_address(cluster)  # a typo found before --out is made
        if teams and opponent is None:
            raise GPError(f"--team {teams[0]}: expected --opponent CONTROLLER beside it (the "
                          "opponent whose other team it flies against), got none")  # fmt: skip
        if opponent is not None:
            check_teams(controllers, opponent)  # before a guard map is described with them
        named = controllers + ((opponent,) if opponent is not None else ())
        given_roles = _parse_roles(roles)
        setup = _setup(configs, inline, _teams(named, given_roles))
        if opponent is not None:
            _check_guard_maps(setup.configurations, opponent)
        names = controller_labels(controllers, labels)
        names += controller_labels(named[len(controllers) :], ())  # the opponent's own
        speeds = speeds_by_controller(named, names, setup.max_speed, _parse_speeds(max_speeds))
        counts = roles_by_controller(named, names, given_roles)
        with tempfile.TemporaryDirectory(prefix="gp-compare-") as staging:
            # converted before --out is claimed: a bad controller leaves no --out behind
            staged = (
                resolve_controllers(controllers, labels, Path(staging), speeds, counts)
                if opponent is None
                else resolve_against(
                    controllers, labels, opponent, team_numbers(teams), Path(staging), speeds,
                    counts,
                )
            )  # fmt: skip
            check_flights(staged, setup.configurations)
            for line in flown_lines(staged):
                click.echo(line, err=True)
            with claim(out, "comparison directory", MARKER, _is_comparison, force):
                resolved = keep_controllers(staged, out / "controllers")
                trials = trials or setup.trials
                comparison = Comparison(
                    resolved, setup.configurations, trials, _or(seed, setup.seed)
                )
                _fly(comparison, workers, timeout, out, cluster)


def _check_guard_maps(configurations: tuple[Configuration, ...], opponent: str) -> None:
    """--opponent judges a guard mission's teams: every configuration must be one."""
    for g in configurations:
        if g.mission != "guard":
            raise GPError(
                f"--opponent {opponent}: judges the teams of a guard mission; expected every "
                f"configuration on a guard map (e.g. --config guard), got {g.name} on map "
                f"{g.map} (mission {g.mission})"
            )


def _is_comparison(directory: Path) -> bool:
    """A comparison directory written before claim's marker (MARKER) was."""
    return any((directory / name).exists() for name in ("report.md", "trials.csv", "timing.json"))


def _setup(configs: str | None, inline: tuple[str, ...], teams: tuple[str, ...]) -> Setup:
    if inline and configs:
        raise GPError("give a configurations file (--configs) or --config options, not both")
    return (
        parse_inline(inline, teams) if inline else load_configurations(configs or "thesis", teams)
    )


def _teams(named: tuple[str, ...], given: dict[str, tuple[int, ...]]) -> tuple[str, ...]:
    """The roles of the first controller of several (--roles, else a run's own), as the
    setting that describes a guard map whose configuration gives none (configurations)."""
    for spec in named:
        counts = given.get(spec) or run_roles(spec)
        if len(counts) > 1:
            return (f"roles={','.join(map(str, counts))}",)
    return ()


def _or(value: int | None, default: int) -> int:
    return default if value is None else value


def _fly(
    comparison: Comparison, workers: int | None, timeout: float, out: Path, cluster: str | None
) -> None:
    """Every trial of ``comparison``, then the report and timing.json in ``out``."""
    start = time.monotonic()
    with simulator(cluster, workers, timeout) as (simulate, workers):
        results = run_chunks(comparison.plan(), comparison.seed, simulate, workers, sys.stderr)
    write_report(out, comparison, results)
    seconds = time.monotonic() - start
    timing = {"trials": len(results), "workers": workers, "wall_seconds": round(seconds, 3)}
    write_atomically(out / "timing.json", json.dumps(timing, indent=2) + "\n")
    click.echo(f"{len(results)} trials in {seconds:.1f} s; report in {out / 'report.md'}", err=True)


def _parse_roles(options: tuple[str, ...]) -> dict[str, tuple[int, ...]]:
    roles: dict[str, tuple[int, ...]] = {}
    for option in options:
        name, _, value = option.partition("=")
        try:
            counts = tuple(int(word) for word in value.split(","))
        except ValueError:
            counts = ()
        if not name or not counts or min(counts) < 1:
            raise GPError(
                f"--roles: expected CONTROLLER=N,N,... with vehicle counts N ≥ 1, got {option!r}"
            )
        roles[name] = counts
    return roles


def _parse_speeds(options: tuple[str, ...]) -> dict[str, float]:
    speeds: dict[str, float] = {}
    for option in options:
        name, _, value = option.partition("=")
        try:
            speeds[name] = float(value)
        except ValueError:
            speeds[name] = 0.0
        if not name or not (math.isfinite(speeds[name]) and speeds[name] > 0):
            raise GPError(
                f"--max-speed: expected CONTROLLER=V with a finite speed V > 0, got {option!r}"
            )
    return speeds
