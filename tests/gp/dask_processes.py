"""Real ``dask scheduler`` and ``dask worker`` processes on 127.0.0.1, for the cluster tests.

Every process started here is stopped at the end by its own pid, whatever the test did.
"""

import contextlib
import csv
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

BIN = Path(sys.executable).parent
WAIT_SECONDS = 120.0


def free_port():
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def rows(path):
    if not path.is_file():
        return 0
    with open(path, newline="") as handle:
        return max(0, len(list(csv.reader(handle))) - 1)


def until(condition, what, seconds=WAIT_SECONDS):
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"gave up waiting for {what}")
        time.sleep(0.05)


class DaskProcesses:
    """A scheduler on a free port, the workers and runs a test starts, and a client that
    watches them."""

    def __enter__(self):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.processes = []
        self.scheduler = self._start(
            "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
            "--dashboard-address", "127.0.0.1:0", "--no-show",
        )  # fmt: skip
        from distributed import Client

        self.client = Client(self.address, timeout=WAIT_SECONDS)
        return self

    def _start(self, kind, *args):
        process = subprocess.Popen(
            [str(BIN / "dask"), kind, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        self.processes.append(process)
        return process

    def worker(self, nanny=True, threads=1):
        """A ``dask worker`` of ``threads`` threads, once it has joined the scheduler."""
        joined = len(self.client.nthreads())
        args = [self.address, "--nthreads", str(threads), "--nworkers", "1", "--host", "127.0.0.1"]
        process = self._start("worker", *args, "--no-dashboard", *([] if nanny else ["--no-nanny"]))
        until(lambda: len(self.client.nthreads()) > joined, "a worker to join")
        return process

    def start_evolve(self, args, bin_folder):
        command = [str(bin_folder / "gp"), "evolve", *args, "--cluster", self.address, "--quiet"]
        pipes = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE}
        process = subprocess.Popen(command, text=True, **pipes)
        self.processes.append(process)
        return process

    def wait_for_rows(self, path, rows_written):
        until(lambda: rows(path) >= rows_written, f"{rows_written} rows in {path}")

    def kill_while_busy(self, worker, path, rows_written):
        """SIGKILL ``worker`` (started without a nanny) while it runs a task, once the run
        has written ``rows_written`` rows."""
        self.wait_for_rows(path, rows_written)
        address = next(a for a, pid in self.client.run(os.getpid).items() if pid == worker.pid)
        until(lambda: self.client.processing([address])[address], "the worker to be busy")
        worker.send_signal(signal.SIGKILL)
        worker.wait()

    def __exit__(self, *exc):
        with contextlib.suppress(Exception):
            self.client.close(timeout=5)
        for process in reversed(self.processes):
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
        for process in self.processes:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
