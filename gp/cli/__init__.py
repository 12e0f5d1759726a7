"""The ``gp`` command group: the engine's ``gp evolve`` and the experiment tools.

Each command's module is imported when the command is asked for, not before: together
they import scipy, matplotlib and dask's distributed, some 2 s of a call that needs none
of them (``gp evolve --help``, a refused option).
"""

from __future__ import annotations

import importlib

import click

COMMANDS = {  # name: the module that defines it, as an attribute of the same name
    "arms": "gp.cli.arms_command",
    "coevolve": "gp.cli.coevolve_command",
    "compare": "gp.cli.compare_command",
    "evolve": "gp.cli.evolve_command",
    "multirun": "gp.cli.multirun_command",
    "report": "gp.cli.report_command",
}


class LazyGroup(click.Group):
    """A group whose commands are imported on first use (click's lazy-loading pattern)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted([*super().list_commands(ctx), *COMMANDS])

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS:
            return super().get_command(ctx, cmd_name)
        command = getattr(importlib.import_module(COMMANDS[cmd_name]), cmd_name)
        if not isinstance(command, click.Command):  # a programming error, not a user's
            raise TypeError(f"{COMMANDS[cmd_name]}.{cmd_name}: expected a click command")
        return command


@click.group(cls=LazyGroup)
@click.version_option(package_name="swarm-gp")
def main() -> None:
    """Genetic programming of UAV swarm controllers (docs/model.md §9)."""
