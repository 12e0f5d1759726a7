"""The programs gp runs (``convert``, ``simulate``, ``gp`` itself): where each is, what
one call gives, and calls that start the program afresh each time.

:class:`ProcessPool` starts ``PROGRAM ARGS...`` for every call (the thesis's pipeline, and
the yardstick for what :class:`gp.evaluation.pool.ServerPool`'s long-lived servers save); both pools
answer with an :class:`Answer`. ``run`` never raises for the program's sake: a call that
fails has ``exit != 0``, one that takes longer than ``timeout`` seconds has ``timed_out``
and is killed with everything it started: every program runs as the leader of its own
process group (:func:`start_owned`), and the whole group is killed (:func:`kill_tree`).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from gp.errors import GPError
from primitives.lifeline import kill_tree, start_owned

DIED = -1  # ``Answer.exit`` when the program died, timed out or did not answer properly


@dataclass(frozen=True)
class Answer:
    """What one command line gave: its exit status, its output and how long it took."""

    exit: int
    stdout: str
    stderr: str
    timed_out: bool = False
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return self.exit == 0 and not self.timed_out


def program_path(program: str) -> str:
    """The console script ``program`` of this environment (beside the running Python);
    a name with a ``/`` is taken as a path."""
    if "/" in program:
        return program
    beside = Path(sys.executable).parent / program
    if beside.exists():
        return str(beside)
    found = shutil.which(program)
    if found is None:
        raise GPError(f"cannot find the program {program!r} beside {sys.executable} or on PATH")
    return found


def command_name(program: str) -> str:
    """``program`` as a user types it to run this environment's: its bare name where PATH
    finds this very program, else its path (``.venv/bin/gp`` in a clone whose virtual
    environment is not activated), for the commands the programs print."""
    beside = Path(sys.executable).parent / program
    found = shutil.which(program)
    if not beside.exists() or (found and Path(found).resolve() == beside.resolve()):
        return program
    here = Path.cwd()
    if here == Path(here.anchor) or not beside.absolute().is_relative_to(here):
        return str(beside.absolute())
    return str(beside.absolute().relative_to(here))


class ProcessPool:
    """The same API, one new process per call, at most ``workers`` at a time."""

    def __init__(self, program: str, workers: int, timeout: float) -> None:
        self.path = program_path(program)
        self.timeout = timeout
        self._slots = threading.BoundedSemaphore(max(1, workers))

    def run(self, args: list[str], timeout: float | None = None) -> Answer:
        timeout = timeout or self.timeout
        with self._slots:
            start = time.monotonic()  # the call's own time: the wait for a slot aside
            process = start_owned([self.path, *args], stdin=subprocess.DEVNULL)
            try:
                stdout, stderr = process.communicate(timeout=timeout)
            except subprocess.TimeoutExpired:
                kill_tree(process)
                stdout, stderr = process.communicate()
                stderr = f"no answer within {timeout:g} s\n{stderr}"
                return Answer(DIED, stdout, stderr, True, time.monotonic() - start)
            except BaseException:  # an interrupted run leaves no program behind
                kill_tree(process)
                raise
        return Answer(process.returncode, stdout, stderr, False, time.monotonic() - start)

    def close(self) -> None:
        pass

    def __enter__(self) -> ProcessPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
