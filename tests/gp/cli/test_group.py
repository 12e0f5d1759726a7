"""The ``gp`` group: every command listed and found, each imported only when asked for."""

import subprocess
import sys

import click
import pytest
from click.testing import CliRunner

from gp.cli import COMMANDS, main

HEAVY = ("scipy.stats", "matplotlib", "distributed")  # seconds to import; no --help needs one


def test_help_lists_every_command_with_its_summary():
    done = CliRunner().invoke(main, ["--help"])
    assert done.exit_code == 0
    rows = [line.split(maxsplit=1) for line in done.output.split("Commands:")[1].splitlines()]
    listed = {row[0]: row[1] for row in rows if len(row) == 2 and line_is_a_command(row[0])}
    assert sorted(listed) == sorted(COMMANDS)
    assert all(summary.strip() for summary in listed.values())  # each its own first line


def line_is_a_command(word: str) -> bool:
    return word.isalpha() and word.islower()


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_command_is_the_one_its_module_defines(name):
    command = main.get_command(click.Context(main), name)
    assert isinstance(command, click.Command) and command.name == name


def test_an_unknown_command_is_refused_with_the_usage():
    done = CliRunner().invoke(main, ["evolv"])
    assert done.exit_code == 2 and "No such command 'evolv'" in done.output


@pytest.mark.parametrize("name", ["evolve", "multirun", "compare", "arms"])
def test_a_command_s_help_imports_none_of_the_slow_libraries(name):
    code = (
        "import sys\nfrom gp.cli import main\n"
        f"try:\n    main([{name!r}, '--help'])\nexcept SystemExit:\n    pass\n"
        f"print([m for m in {HEAVY!r} if m in sys.modules])"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip().splitlines()[-1] == "[]"
