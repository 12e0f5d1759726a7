"""The ``gp`` command group: the engine's ``gp evolve`` and the experiment tools."""

from __future__ import annotations

import click

from gp.cli.arms_command import arms
from gp.cli.coevolve_command import coevolve
from gp.cli.compare_command import compare
from gp.cli.evolve_command import evolve
from gp.cli.multirun_command import multirun
from gp.cli.report_command import report


@click.group()
@click.version_option(package_name="swarm-gp")
def main() -> None:
    """Genetic programming of UAV swarm controllers (docs/model.md §9)."""


main.add_command(evolve)
main.add_command(coevolve)
main.add_command(compare)
main.add_command(multirun)
main.add_command(report)
main.add_command(arms)
