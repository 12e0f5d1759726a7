"""A child started with child_environment() dies with its parent, even after kill -9."""

import os
import signal
import subprocess
import sys
import textwrap

from primitives.lifeline import PARENT_VARIABLE, watch_parent
from tests.processes import gone

CHILD = "from primitives.lifeline import watch_parent; watch_parent(); import time; time.sleep(60)"
PARENT = textwrap.dedent(
    f"""\
    import subprocess, sys, time
    from primitives.lifeline import child_environment
    child = subprocess.Popen([sys.executable, "-c", {CHILD!r}], env=child_environment())
    print(child.pid, flush=True)
    time.sleep(60)
    """
)


def test_a_watching_child_dies_when_its_parent_is_killed():
    parent = subprocess.Popen([sys.executable, "-c", PARENT], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    assert not gone(child, within=0.5)  # alive while its parent is
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    parent.stdout.close()
    assert gone(child), f"child {child} outlived its parent"


def test_nothing_is_watched_without_a_named_parent(monkeypatch):
    monkeypatch.delenv(PARENT_VARIABLE, raising=False)
    assert watch_parent() is False


def test_the_variable_is_not_passed_on(monkeypatch):
    monkeypatch.setenv(PARENT_VARIABLE, str(os.getppid()))
    assert watch_parent() is True
    assert PARENT_VARIABLE not in os.environ
