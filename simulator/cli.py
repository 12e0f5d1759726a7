"""``simulate``: fly a swarm with a controller on a map and report its fitness
(docs/model.md §4–§7)."""

from __future__ import annotations

import sys
import textwrap
import time
from pathlib import Path
from typing import Any, TextIO

import click

from primitives.atomic_write import write_atomically
from primitives.click_types import Seconds
from primitives.lifeline import watch_parent
from primitives.serve import serve_forever
from primitives.settings import parse_settings
from primitives.streams import private_stdout, reader_gone, write_stdout
from simulator import kernels
from simulator.config import SimConfig
from simulator.deadline import OFF, fly_within
from simulator.errors import SimulationError
from simulator.inputs import flight_end
from simulator.loading import (
    SHIPPED,
    LoadedController,
    controller_output_to_stderr,
    load_controller,
    run_note,
)
from simulator.maps import MAP_NAMES, WorldMap, load_map
from simulator.missions import check_flight
from simulator.output import checked_finite, report, summary, to_json
from simulator.preflight import check_size, check_targets
from simulator.teams import check_teams
from simulator.trial import flight_steps, flown_compiled, run_trials

# the shipped controllers' names, wrapped here: click would break a name at its hyphens
_SHIPPED_NAMES = "\n".join(textwrap.wrap(", ".join(SHIPPED), 76, break_on_hyphens=False))
HELP = f"""Fly a swarm with CONTROLLER on a map and report its fitness (lower is better).

CONTROLLER is a controller module (a .py file written by `convert`), a run directory of
gp evolve (its champion.py, the run's result, when it has one, else its best.py; name
RUN/best.py to fly its best of run), or a shipped controller by name (the thesis's
hand-coded controller, literal or with unit urges, and its kin for the recon and guard
missions):

\b
{_SHIPPED_NAMES}

A controller module is Python code and is run as such: load only files you trust.

--map takes a shipped map ({", ".join(MAP_NAMES)}) or a map file (TOML). Trial k uses
seed S + k. Any parameter can be set with --set NAME=VALUE (e.g. --set beta=0.2).
"""


ARGS = "simulate.args"  # where the command keeps its raw arguments (Context.meta)


class _Simulate(click.Command):
    """The command, keeping its raw arguments: --timeout flies them again in a child."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        ctx.meta[ARGS] = list(args)
        return super().parse_args(ctx, args)


@click.command(cls=_Simulate, help=HELP)
@click.argument("controller", required=False)
@click.option("--map", "map_name", default="baseline", show_default=True, help="name or path")
@click.option("--trials", type=click.IntRange(min=1), default=1, show_default=True)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option("--vehicles", type=click.IntRange(min=1), help="swarm size [20]")
@click.option("--time", "end_time", type=float, help="simulation time [the map's]")
@click.option("--max-speed", type=float, help="maximum speed [2.0]")
@click.option("--dt", type=float, help="control step [0.05]")
@click.option("--set", "settings", multiple=True, metavar="NAME=VALUE", help="any parameter")
@click.option("--json", "as_json", is_flag=True, help="print the JSON object instead")
@click.option(
    "--out",
    type=click.Path(dir_okay=False),
    help="write the JSON object here too (the table, or with --json the object, is printed)",
)
@click.option("--render", "png", type=click.Path(dir_okay=False), help="picture of trial 0")
@click.option("--animate", "gif", type=click.Path(dir_okay=False), help="GIF of trial 0")
@click.option(
    "--trace", type=click.Path(dir_okay=False), help="every state of every step (.npz or .csv)"
)
@click.option("--gui", is_flag=True, help="replay trial 0 in pybullet's window")
@click.option(
    "--timeout",
    type=Seconds(min=0, max=1e6),
    default=OFF,
    metavar="SECONDS",
    help="end with an error if no answer came within SECONDS, stopping the flight and "
    "whatever it started [0: never; not for --serve, whose caller times each request]",
)
@click.option("--serve", "serving", is_flag=True, help="answer command lines on stdin (JSON)")
@click.option(
    "--describe", is_flag=True, help="print the map and parameters as JSON, without flying"
)
@click.version_option(package_name="swarm-gp")
def main(
    controller: str | None,
    map_name: str,
    trials: int,
    seed: int,
    timeout: float,
    serving: bool,
    describe: bool,
    **options: Any,
) -> None:
    if timeout != OFF and (serving or sys.stdout is not sys.__stdout__):
        raise click.UsageError(
            "--timeout: expected a simulate of its own, got --serve or a request to one "
            "(the server's caller times each request, as gp's --timeout does)"
        )
    if serving:
        serve_forever(main)
        return
    watch_parent()  # started by gp: dies with it
    try:
        if timeout != OFF:
            ctx = click.get_current_context()
            ctx.exit(fly_within(ctx.meta[ARGS], timeout))
        out = _output_stream()
        check_outputs(options)
        world, config = load_map(map_name), _config(options)
        check_targets(world, config)
        check_flight(world.mission, config.dt, flight_end(config, world), world.name)
        check_teams(config, world)
        check_size(config, world, trials, _wants_pictures(options))
        if describe:
            flown = config.replace(time=flight_steps(config, world)[0])  # the map's, if unset
            described: dict[str, object] = {"map": world.to_dict(), "config": flown.to_dict()}
            # gp tells its user; its evaluations fly their PROGRAM compiled
            described["kernels_compiled"] = kernels.compiled_before(kernels.COMPILED_FLIGHT)
            _emit(out, to_json(described))
            return
        if controller is None:
            raise click.UsageError("Missing argument 'CONTROLLER'.")
        _simulate(out, controller, world, config, trials, seed, options)
    except SimulationError as exc:
        raise click.ClickException(str(exc)) from None


def _compiles(controller: LoadedController, watched: bool) -> bool:
    """Whether this flight's kernels must be compiled first, said wherever stderr goes
    (logs too): the whole-batch kernel for a PROGRAM, the step's for the others."""
    path = (
        kernels.COMPILED_FLIGHT if flown_compiled(controller, watched) else kernels.STEPWISE_FLIGHT
    )
    compiling = not kernels.compiled_before(path)
    if compiling:
        click.echo(f"simulate: {kernels.COMPILE_NOTICE}", err=True)
    return compiling


def _output_stream() -> TextIO:
    """Where the results go. A process of its own keeps the real fd 1 to itself and points
    fd 1 at stderr, so a controller's prints cannot corrupt them (under click's test
    runner and in --serve, the output is already a capture)."""
    if sys.stdout is not sys.__stdout__:
        return sys.stdout
    try:
        if sys.stdout is None:
            raise OSError("it is closed")
        return private_stdout()
    except OSError as exc:
        raise SimulationError(f"cannot write standard output: {exc.strerror or exc}") from None


def _simulate(
    out: TextIO,
    name: str,
    world: WorldMap,
    config: SimConfig,
    trials: int,
    seed: int,
    options: dict[str, Any],
) -> None:
    pictures = _wants_pictures(options)
    if pictures:
        from simulator import render  # matplotlib: imported only when asked for

        if options["gui"]:
            _check_gui(trials)
            render.check_display()
    trace = render.Trace() if pictures else None
    steers: list[dict] = []
    with controller_output_to_stderr():
        controller = load_controller(name)
        if (note := run_note(name)) is not None:
            click.echo(note, err=True)
        compiling = _compiles(controller, pictures or options["gui"])
        start = time.monotonic()
        if options["gui"]:  # trial 0 live in the window, the user steering its targets
            results, steers, world = _fly_in_window(controller, world, config, seed, trace)
        else:
            results = run_trials(controller, world, config, seed, trials, trace)
    if compiling:
        seconds = time.monotonic() - start
        click.echo(f"simulate: kernels compiled, and flown, in {seconds:.0f} s", err=True)
    obj = report(checked_finite(results), controller, world, config)
    if options["gui"]:
        obj["steering"] = steers
    files: list[tuple[str, str | bytes]] = (
        [(options["out"], to_json(obj))] if options["out"] else []
    )
    arrays = trace.arrays() if trace else None
    if arrays is not None:
        files += render.pictures(arrays, world, config, obj, options)
    written = [_write(path, data) for path, data in files]  # all files before the output
    _emit(out, to_json(obj) if options["as_json"] else summary(obj) + "\n")
    for path in written:
        click.echo(f"wrote {path}", err=True)


def _check_gui(trials: int) -> None:
    if trials != 1:
        raise SimulationError(
            f"--gui flies one trial live in pybullet's window: expected --trials 1, got {trials}"
        )


def _fly_in_window(
    controller: LoadedController, world: WorldMap, config: SimConfig, seed: int, trace: Any
) -> tuple[list, list[dict], WorldMap]:
    """The trial flown in pybullet's window at its own pace, steered by its sliders."""
    from simulator.steering import Sliders, fly_steered

    window = Sliders(world, config, pace=config.dt)
    try:
        result, steers, flown = fly_steered(controller, world, config, seed, window, trace)
    finally:
        window.close()
    if trace is not None:
        trace.steering = [s.to_dict() for s in steers]
    return [result], [s.to_dict() for s in steers], flown


# each output file's option and the endings its format takes (--out: the JSON object, any name)
_ENDINGS = {"png": (".png",), "gif": (".gif",), "trace": (".npz", ".csv")}
_FLAGS = {"out": "--out", "png": "--render", "gif": "--animate", "trace": "--trace"}


def check_outputs(options: dict) -> None:
    """Refuse, before flying, two outputs on one path (one would overwrite the other) and a
    picture or trace whose name ends otherwise than its format."""
    paths = {key: options[key] for key in _FLAGS if options[key]}
    for key, path in paths.items():
        endings = _ENDINGS.get(key)
        if endings and not path.lower().endswith(endings):
            raise SimulationError(
                f"{_FLAGS[key]} {path}: expected a file name ending in {' or '.join(endings)}"
            )
    seen: dict[str, str] = {}
    for key, path in paths.items():
        where = str(Path(path).resolve())
        if where in seen:
            raise SimulationError(
                f"{seen[where]} and {_FLAGS[key]} both name {path}: expected a file each"
            )
        seen[where] = _FLAGS[key]


def _wants_pictures(options: dict) -> bool:
    return any(options[key] for key in ("png", "gif", "trace", "gui"))


def _write(path: str, data: str | bytes) -> str:
    try:
        write_atomically(path, data)
    except OSError as exc:
        raise SimulationError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


def _emit(out: TextIO, text: str) -> None:
    try:
        write_stdout(text, out)
    except OSError as exc:
        if reader_gone(exc):
            raise  # `simulate ... | head`: click ends it quietly, as Unix tools do
        raise SimulationError(f"cannot write standard output: {exc.strerror}") from None


_OWN_OPTIONS = {"vehicles": "vehicles", "end_time": "time", "max_speed": "max_speed", "dt": "dt"}


def _config(options: dict) -> SimConfig:
    """The options, then --set; a parameter given both ways is refused (neither would win
    silently)."""
    given = {key: options[name] for name, key in _OWN_OPTIONS.items() if options[name] is not None}
    settings = parse_settings(options["settings"], SimConfig, SimulationError)
    for key in given.keys() & settings.keys():
        flag = "--" + key.replace("_", "-")
        raise SimulationError(
            f"--set {key}={settings[key]} and {flag} {given[key]}: expected {key} once, got both"
        )
    return SimConfig().replace(**given, **settings)
