"""simulate --timeout: a flight with no answer in time ends with one error line, exit 1,
and nothing of it left running; one in time answers as without it."""

import io
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from primitives.serve import request_line, serve
from simulator.cli import main
from tests.processes import gone
from tests.simulator.conftest import controller_path

SIMULATE = str(Path(sys.executable).parent / "simulate")


def simulate(*args: str, **options) -> subprocess.CompletedProcess:
    return subprocess.run([SIMULATE, *args], capture_output=True, text=True, **options)


@pytest.fixture(scope="module", autouse=True)
def kernels_compiled():
    """Both flights' kernels compiled before any deadline is timed: a compile inside one
    (1-2 minutes) is not what these tests time, and its notice is not their stderr. (One CI
    run found them uncached: test_numba_cache had left NUMBA_CACHE_DIR set to a removed
    folder in its worker, since mended; this stays as the guard.)"""
    for controller in ("handcoded", controller_path("appendix_d")):
        done = simulate(controller, "--time", "1")
        assert done.returncode == 0, done.stderr


@pytest.mark.parametrize(
    ("args", "seconds"),
    [
        ([controller_path("sleeps")], 2),  # a controller asleep for 1,000 s
        ([controller_path("spawns_a_sleeper")], 2),  # ... with a child of its own
        # a compiled flight of 2,000,000 steps holds the interpreter throughout
        ([controller_path("appendix_d"), "--time", "100000"], 3),
    ],
)
@pytest.mark.default_cases(1)
def test_no_answer_in_time_is_one_error_line_and_nothing_left_running(args, seconds, tmp_path):
    pid_file = tmp_path / "sleeper.pid"
    start = time.monotonic()
    env = {**os.environ, "SLEEPER_PID_FILE": str(pid_file)}
    done = simulate(*args, "--timeout", str(seconds), env=env, timeout=60)
    took = time.monotonic() - start
    assert done.returncode == 1, done.stderr
    assert done.stderr == (
        f"Error: no answer within {seconds} s (--timeout {seconds}): expected the flight to "
        "end sooner; it was stopped, with everything it started\n"
    )
    assert done.stdout == "" and seconds <= took < seconds + 10
    assert pid_file.exists() == args[0].endswith("spawns_a_sleeper.py")
    if pid_file.exists():
        assert gone(int(pid_file.read_text()))  # the controller's own child too


@pytest.mark.parametrize(
    ("args", "code", "stderr"),
    [
        (["handcoded", "--time", "1", "--json"], 0, ""),
        (["--time", "1", "--", "handcoded"], 0, ""),  # the child's --timeout 0 before "--"
        (["--describe", "--map", "map3"], 0, ""),
        (["handcoded", "--max-speed", "0.5"], 1, "Error: config max_speed: expected at least"),
        (["handcoded", "--trials", "0"], 2, "Invalid value for '--trials'"),
    ],
)
@pytest.mark.default_cases(1)
def test_an_answer_in_time_is_the_answer_without_timeout(args, code, stderr):
    timed, plain = simulate("--timeout", "60", *args), simulate(*args)
    assert (timed.returncode, timed.stdout, timed.stderr) == (
        plain.returncode, plain.stdout, plain.stderr,
    )  # fmt: skip
    assert timed.returncode == code and stderr in timed.stderr


@pytest.mark.parametrize("seconds", ["nan", "-1", "inf", "1e7"])
def test_a_timeout_not_of_0_to_1e6_seconds_is_a_usage_error(seconds):
    result = CliRunner().invoke(main, ["handcoded", "--timeout", seconds])
    assert result.exit_code == 2 and "Invalid value for '--timeout'" in result.stderr


@pytest.mark.parametrize("args", [["--serve", "--timeout", "5"], ["handcoded", "--timeout", "5"]])
def test_a_server_and_its_requests_refuse_timeout(args):
    """A server's caller times its requests (gp's --timeout); a request is no process of
    its own to stop. Here CliRunner stands in for the request's captured output."""
    result = CliRunner().invoke(main, args, input="")
    assert result.exit_code == 2
    assert "--timeout: expected a simulate of its own, got --serve or a request" in result.stderr


def test_a_request_with_timeout_is_refused_and_the_server_goes_on():
    requests = (["handcoded", "--time", "1", "--timeout", "5"], ["handcoded", "--time", "1"])
    out = io.StringIO()
    serve(main, io.StringIO("".join(request_line(args) for args in requests)), out)
    refused, flown = (json.loads(line) for line in out.getvalue().splitlines())
    assert refused["exit"] == 2 and "--timeout: expected a simulate of its own" in refused["stderr"]
    assert flown["exit"] == 0 and "mean fitness" in flown["stdout"]
