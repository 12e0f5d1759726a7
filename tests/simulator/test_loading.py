"""Loading and calling a controller: a process the controller forks is its own, never a
second simulator (real processes: a fork inside pytest would copy the test run)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.simulator.conftest import controller_path

SIMULATE = str(Path(sys.executable).parent / "simulate")
FORKS = """import os

TERMINALS = ("myCurVelocity",)


def control(s):
    pid = os.fork()
    if pid == 0:
        {child}
    else:
        os.waitpid(pid, 0)
    return s.myCurVelocity
"""
FORKS_ON_IMPORT = """import os

TERMINALS = ("myCurVelocity",)


def control(s):
    return s.myCurVelocity


if os.fork() == 0:
    {child}
else:
    os.wait()
"""


def flight(controller: str) -> subprocess.CompletedProcess:
    args = [SIMULATE, controller, "--time", "1", "--trials", "2", "--json"]
    return subprocess.run(args, capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def straight() -> list[dict]:
    """The trials of the same controller without its forks."""
    return json.loads(flight(controller_path("keep_velocity")).stdout)["trials"]


@pytest.mark.parametrize(
    ("module", "child", "stderr"),
    [
        # the child's os._exit was the parent's error: 20 error lines, 10 times as long, exit 0
        (FORKS, "os._exit(0)", ""),
        (FORKS, "raise SystemExit(3)", ""),
        (FORKS, "pass  # returns: it would fly on beside the simulator", ""),
        (FORKS, "1 / 0", "a process it forked raised ZeroDivisionError: division by zero\n"),
        (FORKS, "raise SystemExit('bye')", "a process it forked exited: bye\n"),
        (FORKS_ON_IMPORT, "os._exit(0)", ""),
        (FORKS_ON_IMPORT, "pass", ""),
    ],
)
@pytest.mark.default_cases(1)
def test_a_forked_process_ends_where_it_leaves_the_controller(
    module, child, stderr, straight, tmp_path
):
    controller = tmp_path / "forks.py"
    controller.write_text(module.format(child=child))
    done = flight(str(controller))
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["trials"] == straight
    # the children's lines, once per forked call (20 steps of 2 trials flown as a batch)
    lines = set(done.stderr.splitlines(keepends=True))
    assert lines == ({f"controller {controller}: {stderr}"} if stderr else set())
