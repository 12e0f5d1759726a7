"""Run many command lines of one program (``convert``, ``simulate``) from worker threads.

Two interchangeable pools with the same small API:

- :class:`ServerPool` keeps up to ``workers`` long-lived ``PROGRAM --serve`` processes
  and hands each call to an idle one, so Python, numpy and pybullet start once per
  worker, not once per call; it is the client end of :mod:`primitives.serve`'s protocol;
- :class:`gp.evaluation.programs.ProcessPool` starts ``PROGRAM ARGS...`` afresh for every call (the
  thesis's pipeline, and the yardstick for what the servers save).

Example::

    with ServerPool("simulate", workers=2, timeout=60) as pool:
        answer = pool.run(["ind.py", "--map", "baseline", "--out", "ind.json"])
        if answer.exit != 0:
            print(answer.stderr)

``run(args, timeout=None)`` may be called from several threads at once and never raises
for the program's sake: a call that fails has ``exit != 0``; one that takes longer than the
pool's (or the call's) ``timeout`` seconds has ``timed_out``; a server that hangs, dies or
answers garbage is killed, with everything it started, and replaced by a fresh one at the
next call. Servers die with the process that started them, even after ``kill -9`` of it
(:mod:`primitives.lifeline`).
"""

from __future__ import annotations

import collections
import contextlib
import queue
import subprocess
import threading
import time
from collections.abc import Sequence

from gp.errors import GPError
from gp.evaluation.programs import DIED, Answer, ProcessPool, program_path
from primitives.lifeline import kill_tree, start_owned
from primitives.serve import parse_answer, request_line

__all__ = ["ServerPool", "close_all", "make_pool"]

GRACE = 5.0  # seconds a server may take to end once its input has ended


class _Server:
    """One ``PROGRAM --serve`` process, its answers read by a thread into a queue."""

    def __init__(self, path: str) -> None:
        self.process = start_owned([path, "--serve"], stdin=subprocess.PIPE, bufsize=1)
        stdin, stdout, stderr = self.process.stdin, self.process.stdout, self.process.stderr
        assert stdin is not None and stdout is not None and stderr is not None  # all PIPEs
        self.stdin, self.stdout, self.stderr = stdin, stdout, stderr
        self.lines: queue.Queue[str | None] = queue.Queue()
        self.stderr_tail: collections.deque[str] = collections.deque(maxlen=40)
        threading.Thread(target=self._read_stdout, daemon=True).start()
        threading.Thread(target=self._read_stderr, daemon=True).start()

    def _read_stdout(self) -> None:
        with self.stdout:
            for line in self.stdout:
                self.lines.put(line)
        self.lines.put(None)

    def _read_stderr(self) -> None:
        with self.stderr:
            for line in self.stderr:
                self.stderr_tail.append(line)

    def request(self, args: list[str], timeout: float) -> Answer:
        start = time.monotonic()
        try:
            self.stdin.write(request_line(args))
            self.stdin.flush()
        except OSError:
            return self._failed("the server died before the request", start)
        noise: list[str] = []
        while (left := timeout - (time.monotonic() - start)) > 0:
            try:
                line = self.lines.get(timeout=left)
            except queue.Empty:
                break
            if line is None:
                return self._failed("the server died", start, noise)
            answer = _parse_answer(line, time.monotonic() - start)
            if answer is not None:
                return answer
            noise.append(line)  # e.g. a C library printing on the server's stdout
        return self._failed(f"no answer within {timeout:g} s", start, noise, timed_out=True)

    def _failed(
        self, why: str, start: float, noise: Sequence[str] = (), timed_out: bool = False
    ) -> Answer:
        self.kill()
        stderr = f"{why}\n" + "".join(noise) + "".join(self.stderr_tail)
        return Answer(DIED, "", stderr, timed_out, time.monotonic() - start)

    def alive(self) -> bool:
        return self.process.poll() is None

    def kill(self) -> None:
        """Kill the server and whatever it started (its process group)."""
        kill_tree(self.process)
        self.end_input()

    def close(self, grace: float = GRACE) -> None:
        self.end_input()
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.process.wait(timeout=grace)
        self.kill()  # what it started, too

    def end_input(self) -> None:
        """End of input ends the server (it takes a fraction of a second to exit)."""
        with contextlib.suppress(OSError):
            self.stdin.close()


def _parse_answer(line: str, seconds: float) -> Answer | None:
    parsed = parse_answer(line)
    return None if parsed is None else Answer(*parsed, timed_out=False, seconds=seconds)


class ServerPool:
    """Up to ``workers`` ``PROGRAM --serve`` processes, started when first needed."""

    def __init__(self, program: str, workers: int, timeout: float) -> None:
        self.path = program_path(program)
        self.timeout = timeout
        self._idle: queue.Queue[_Server | None] = queue.Queue()
        self._all: list[_Server] = []
        self._lock = threading.Lock()
        for _ in range(max(1, workers)):
            self._idle.put(None)

    def run(self, args: list[str], timeout: float | None = None) -> Answer:
        """Run ``PROGRAM ARGS...`` on an idle server (blocks while all are busy); ``timeout``
        overrides the pool's for this call."""
        server = self._idle.get()
        try:
            if server is None or not server.alive():
                server = self._start()
            answer = server.request(list(args), timeout or self.timeout)
            if not server.alive():
                server = None
            return answer
        finally:
            self._idle.put(server)

    def _start(self) -> _Server:
        server = _Server(self.path)
        with self._lock:
            self._all.append(server)
        return server

    def close(self) -> None:
        close_all([self])

    def take_servers(self) -> list[_Server]:
        """The pool's servers, now no longer the pool's (a later call starts new ones)."""
        with self._lock:
            servers, self._all = self._all, []
        return servers

    def __enter__(self) -> ServerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def close_all(pools: Sequence[ServerPool | ProcessPool], grace: float = GRACE) -> None:
    """Close the pools' servers together: each is told to end first, then each is waited
    for (up to ``grace`` seconds, then killed), so they exit at the same time rather than
    one after the other."""
    servers = [s for pool in pools if isinstance(pool, ServerPool) for s in pool.take_servers()]
    for server in servers:
        server.end_input()
    for server in servers:
        server.close(grace)


def make_pool(
    program: str, workers: int, timeout: float, pipeline: str = "serve"
) -> ServerPool | ProcessPool:
    """A :class:`ServerPool` (``pipeline="serve"``) or a :class:`ProcessPool` (``"process"``)."""
    if pipeline == "serve":
        return ServerPool(program, workers, timeout)
    if pipeline == "process":
        return ProcessPool(program, workers, timeout)
    raise GPError(f"pipeline must be 'serve' or 'process', not {pipeline!r}")
