"""The shared parameter types, driven through a command as the programs use them."""

import click
import pytest
from click.testing import CliRunner

from primitives.click_types import Seconds


@click.command()
@click.option("--timeout", type=Seconds(min=1, max=1e6), default=900.0)
def command(timeout):
    click.echo(repr(timeout))


@pytest.mark.parametrize(
    ("given", "said"),
    [("5", "5.0"), ("1e6", "1000000.0"), ("1", "1.0")],
)
def test_seconds_within_the_range_are_taken(given, said):
    result = CliRunner().invoke(command, ["--timeout", given])
    assert result.exit_code == 0 and result.output.strip() == said


@pytest.mark.parametrize(
    ("given", "message"),
    [
        ("nan", "expected a number of seconds, got 'nan'"),
        ("-nan", "expected a number of seconds, got '-nan'"),
        ("0.5", "0.5 is not in the range 1<=x<=1000000.0"),
        ("inf", "inf is not in the range"),
        ("soon", "'soon' is not a valid number of seconds"),
    ],
)
def test_nonsense_seconds_are_refused(given, message):
    result = CliRunner().invoke(command, ["--timeout", given])
    assert result.exit_code == 2 and message in result.output, result.output
