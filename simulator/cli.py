"""``simulate``: fly a swarm with a controller on a map and report its fitness (SPEC §4–§7)."""

from __future__ import annotations

import sys

import click

from primitives.atomic_write import write_atomically
from primitives.serve import serve
from primitives.settings import parse_settings
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.loading import load_controller
from simulator.maps import MAP_NAMES, load_map
from simulator.output import report, summary, to_json
from simulator.trial import run_trials

HELP = f"""Fly a swarm with CONTROLLER on a map and report its fitness (lower is better).

CONTROLLER is a controller module (a .py file written by `convert`), `handcoded` or
`handcoded-unit` (the thesis's hand-coded controller, literal or with unit urges).
A controller module is Python code and is run as such: load only files you trust.

--map takes a shipped map ({", ".join(MAP_NAMES)}) or a map file (TOML). Trial k uses
seed S + k. Any parameter can be set with --set NAME=VALUE (e.g. --set beta=0.2).
"""


@click.command(help=HELP)
@click.argument("controller", required=False)
@click.option("--map", "map_name", default="baseline", show_default=True, help="name or path")
@click.option("--trials", type=click.IntRange(min=1), default=1, show_default=True)
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--vehicles", type=click.IntRange(min=1), help="swarm size [20]")
@click.option("--time", "end_time", type=float, help="simulation time [the map's]")
@click.option("--max-speed", type=float, help="maximum speed [2.0]")
@click.option("--dt", type=float, help="control step [0.05]")
@click.option("--set", "settings", multiple=True, metavar="NAME=VALUE", help="any parameter")
@click.option("--json", "as_json", is_flag=True, help="print the JSON object instead")
@click.option("--out", type=click.Path(dir_okay=False), help="write the JSON object here")
@click.option("--render", "png", type=click.Path(dir_okay=False), help="picture of trial 0")
@click.option("--animate", "gif", type=click.Path(dir_okay=False), help="GIF of trial 0")
@click.option(
    "--trace", type=click.Path(dir_okay=False), help="every state of every step (.npz or .csv)"
)
@click.option("--gui", is_flag=True, help="replay trial 0 in pybullet's window")
@click.option("--serve", "serving", is_flag=True, help="answer command lines on stdin (JSON)")
@click.option(
    "--describe", is_flag=True, help="print the map and parameters as JSON, without flying"
)
def main(controller, map_name, trials, seed, serving, describe, **options) -> None:
    if serving:
        serve(main, sys.stdin, sys.stdout)
        return
    try:
        if describe:
            obj = {"map": load_map(map_name).to_dict(), "config": _config(options).to_dict()}
            click.echo(to_json(obj), nl=False)
            return
        if controller is None:
            raise click.UsageError("Missing argument 'CONTROLLER'.")
        _simulate(controller, map_name, trials, seed, options)
    except SimulationError as exc:
        raise click.ClickException(str(exc)) from None
    except OSError as exc:  # --out, --render, --animate, --trace
        raise click.ClickException(f"cannot write {exc.filename}: {exc.strerror}") from None


def _simulate(controller_name, map_name, trials, seed, options) -> None:
    world = load_map(map_name)
    config = _config(options)
    controller = load_controller(controller_name)
    wants_pictures = options["png"] or options["gif"] or options["trace"] or options["gui"]
    if wants_pictures:
        from simulator import render  # matplotlib: imported only when asked for

    trace = render.Trace() if wants_pictures else None
    results = run_trials(controller, world, config, seed, trials, trace)
    obj = report(results, controller, world, config)
    if options["out"]:
        write_atomically(options["out"], to_json(obj))
    click.echo(to_json(obj) if options["as_json"] else summary(obj), nl=not options["as_json"])
    if trace:
        render.outputs(trace.arrays(), world, config, options)


def _config(options: dict) -> SimConfig:
    config = SimConfig()
    for name, key in (("vehicles", "vehicles"), ("end_time", "time"), ("max_speed", "max_speed")):
        if options[name] is not None:
            config = config.replace(**{key: options[name]})
    if options["dt"] is not None:
        config = config.replace(dt=options["dt"])
    return config.replace(**parse_settings(options["settings"], SimConfig, SimulationError))
