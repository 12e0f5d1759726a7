"""The ``gp`` command group: the engine's ``gp evolve`` and the experiment tools."""

from __future__ import annotations

import click

from gp.evolve_cli import evolve
from gp.experiments.compare_cli import compare
from gp.experiments.multirun_cli import multirun
from gp.report_cli import report


@click.group()
@click.version_option(package_name="swarm-gp")
def main() -> None:
    """Genetic programming of UAV swarm controllers (docs/model.md §9)."""


main.add_command(evolve)
main.add_command(compare)
main.add_command(multirun)
main.add_command(report)
