"""The ``gp evolve`` processes of a multirun: owned, and stopped together.

Each child leads its own process group (so a stop reaches whatever it started) and is
told to die with the multirun (:mod:`primitives.lifeline`), even if the multirun is
killed with ``kill -9``. :meth:`Children.stop` sends every running child SIGTERM (a
``gp evolve`` then ends as after Ctrl-C: checkpoint kept, servers closed), waits for them,
and kills what is left; children not yet started are not started.
"""

from __future__ import annotations

import contextlib
import signal
import subprocess
import threading
import time
from pathlib import Path

from primitives.lifeline import kill_tree, start_owned

GRACE_SECONDS = 30.0  # a stopped run closes its servers; then its group is killed


class Children:
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._running: dict[int, subprocess.Popen[str]] = {}
        self.stopping = False

    def run(self, command: list[str], log: Path) -> int:
        """Run ``command`` to its end (from a worker thread), output appended to ``log``;
        its exit status (−SIGTERM if the multirun stopped before it started)."""
        with open(log, "a") as out, self._lock:
            if self.stopping:
                return -signal.SIGTERM
            process = start_owned(command, stdin=subprocess.DEVNULL, stdout=out, stderr=out)
            self._running[process.pid] = process
        try:
            return process.wait()
        finally:
            with self._lock:
                self._running.pop(process.pid, None)

    def stop(self, grace: float = GRACE_SECONDS) -> None:
        """Stop every running child and what it started; wait until they are gone."""
        with self._lock:
            self.stopping = True
            processes = list(self._running.values())
        for process in processes:
            kill_tree(process, signal.SIGTERM)
        deadline = time.monotonic() + grace
        for process in processes:
            with contextlib.suppress(subprocess.TimeoutExpired):
                process.wait(timeout=max(0.0, deadline - time.monotonic()))
            kill_tree(process)  # the group: servers too, if any were left
