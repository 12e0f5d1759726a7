"""A user's mistake ends a gp command with 'Error: ...' and exit 1, never a traceback."""

import errno
import subprocess
import sys
from pathlib import Path

import click
import pytest

from gp.errors import GPError, reported_on_the_command_line


@pytest.mark.parametrize(
    ("error", "message"),
    [
        (GPError("bad parameters: trials must be >= 1"), "bad parameters: trials must be >= 1"),
        (FileNotFoundError(errno.ENOENT, "No such file or directory", "a/b.csv"),
         "a/b.csv: No such file or directory"),
        (NotADirectoryError(errno.ENOTDIR, "Not a directory", "/dev/full/x"),
         "/dev/full/x: Not a directory"),
        (OSError(errno.ENOSPC, "No space left on device"), "No space left on device"),
    ],
)  # fmt: skip
def test_errors_become_click_errors_with_the_message(error, message):
    with pytest.raises(click.ClickException) as caught, reported_on_the_command_line():
        raise error
    assert caught.value.message == message


def test_other_exceptions_are_not_hidden():
    with pytest.raises(ZeroDivisionError), reported_on_the_command_line():
        1 / 0  # noqa: B018 - a programming error keeps its traceback


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
@pytest.mark.parametrize(
    "args",
    [
        ["evolve", "--population", "4", "--evaluations", "4", "--out", "/dev/full/run"],
        ["compare", "handcoded", "--config", "baseline:2:1", "--trials", "2", "--out", "/dev/full"],
        ["multirun", "--runs", "1", "--out", "/dev/full"],
    ],
)
@pytest.mark.default_cases(1)
def test_an_output_path_that_cannot_be_a_directory_is_refused(args):
    gp = Path(sys.executable).parent / "gp"
    done = subprocess.run([str(gp), *args], capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert done.stderr.startswith("Error: ") and "/dev/full" in done.stderr
    assert "Not a directory" in done.stderr or "not a directory" in done.stderr
    assert "Traceback" not in done.stderr
