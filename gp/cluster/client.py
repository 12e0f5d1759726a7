"""A Dask cluster that runs the evaluations (``--cluster ADDRESS``), seen from the GP process.

``ADDRESS`` is ``tcp://HOST:PORT``, a running ``dask scheduler``, or ``local[:N]``, a
``distributed.LocalCluster`` of N worker processes on this machine (N: the cores). Every
worker gets the :class:`gp.cluster.worker.ProgramsPlugin`: its own ``convert --serve`` and
``simulate --serve`` servers. ``distributed`` is imported only here and only when a cluster
is asked for: without ``--cluster`` nothing of Dask is loaded.

>>> parse_address("local:3"), parse_address("tcp://10.0.0.5:8786").text
(Address(text='local:3', local=True, workers=3), 'tcp://10.0.0.5:8786')
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import os
import re
import signal
import threading
import time
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any, TypeVar

import click

from gp.cluster.actors import Actors
from gp.errors import GPError
from gp.params import Params
from primitives.workers import worker_count

CONNECT_SECONDS = 20.0  # to reach a scheduler, and to reconnect before giving up
WORKER_SECONDS = 60.0  # how long a scheduler without workers is waited on
IN_FLIGHT_PER_THREAD = 2  # tasks on the cluster per worker thread, by default
LOCAL_PER_CORE = 4  # local:N beyond N = 4 per core starts processes that only wait (and hung)
_TCP = re.compile(r"tcp://(?P<host>[^\s:/]+|\[[0-9a-fA-F:]+\]):(?P<port>\d{1,5})")
_LOCAL = re.compile(r"local(?::(?P<workers>\d+))?")
T = TypeVar("T")
# A local cluster shares the machine with the evaluations: no CPU for what only a dashboard
# or a diagnosis would use. The workers' statistical profiler (every 10 ms), the event
# loops' health checks (20 ms), the system and memory monitors (0.5 s, 0.1 s) cost 8 % of a
# core when idle; so they cost 2 %. A scheduler and workers of one's own keep their config.
LOCAL_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "200ms",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}


@dataclass(frozen=True)
class Address:
    """What ``--cluster`` named: a scheduler's address, or a local cluster of N workers."""

    text: str
    local: bool
    workers: int = 0  # local:N's N (0 for a scheduler's address)


def parse_address(text: str) -> Address:
    """The ``--cluster`` value checked; GPError saying what was expected."""
    tcp, local = _TCP.fullmatch(text), _LOCAL.fullmatch(text)
    if tcp and 0 < int(tcp["port"]) < 65536:
        return Address(text, local=False)
    cores = os.cpu_count() or 1
    if local and 1 <= int(local["workers"] or 1) <= LOCAL_PER_CORE * cores:
        return Address(text, local=True, workers=worker_count(int(local["workers"] or 0)))
    raise GPError(
        "--cluster: expected tcp://HOST:PORT (a running Dask scheduler) or local[:N] "
        f"(N from 1 to {LOCAL_PER_CORE * cores} worker processes on this machine of {cores} "
        f"cores), got {text!r}"
    )


def cluster_option(command: Callable) -> Callable:
    """``--cluster ADDRESS``, for gp evolve, gp compare and gp multirun."""
    return click.option(
        "--cluster",
        metavar="ADDRESS",
        help="Evaluate on a Dask cluster: tcp://HOST:PORT of a running dask scheduler, or "
        "local[:N] for N worker processes here [default: no cluster, local workers].",
    )(command)


class Cluster:
    """A client of a Dask scheduler (and the LocalCluster behind it, if started here)."""

    def __init__(self, client: Any, address: str, local: Any = None) -> None:
        self.client, self.address, self._local = client, address, local
        self.lost = ""  # why the scheduler is gone, once it is
        self._lock = threading.Lock()
        self.token = uuid.uuid4().hex[:12]  # makes this client's task keys its own
        self._calls = itertools.count()  # and each call's: the same key is the same task
        self._actors: dict[type, Actors] = {}

    def threads(self) -> int:
        """The threads of all the cluster's workers now."""
        return sum(self.client.nthreads().values())

    def in_flight(self) -> int:
        """How many tasks to keep on the cluster by default: two per thread, so that a
        thread has its next task at hand when one ends rather than idling through Dask's
        round trip (about 15 ms: the batched messages of client, scheduler and worker)."""
        return IN_FLIGHT_PER_THREAD * max(1, self.threads())

    def describe(self) -> str:
        workers = len(self.client.nthreads())
        return (
            f"dask cluster {self.address}: {workers} workers, {self.threads()} threads; "
            f"dashboard {self.client.dashboard_link}"
        )

    def run(self, function: Callable[[Any], T], argument: Any, key: str, what: str) -> T:
        """``function(argument)`` on a worker; GPError if the cluster cannot give it."""
        from distributed import KilledWorker

        if self.lost:
            raise GPError(self.lost)
        if self.client.status != "running":  # reconnecting: a task now would wait it out (20 s)
            raise GPError(self._gone(ConnectionError("scheduler-connection-lost")))
        unique = f"{key}-{self.token}-{next(self._calls)}"
        try:
            future = self.client.submit(function, argument, key=unique, pure=False)
        except Exception as exc:  # noqa: BLE001 - a closed client, a lost connection
            raise GPError(self._gone(exc)) from None
        try:
            return future.result()
        except KilledWorker as exc:
            raise GPError(
                f"{what} was running on every worker that died ({exc.allowed_failures + 1} "
                "of them): look at the workers' logs"
            ) from None
        except Exception as exc:  # noqa: BLE001 - sorted out below
            if future.status == "error":  # the task itself raised, on the worker
                why = f"{type(exc).__name__}: {exc}"
                raise GPError(f"a worker could not run {what}: {why}") from None
            raise GPError(self._gone(exc, what)) from None

    def actors(self, kind: type) -> Actors:
        """This client's actors of ``kind`` on the workers (gp.cluster.actors), made once."""
        with self._lock:
            if kind not in self._actors:
                self._actors[kind] = Actors(self.client, kind, self.token)
            return self._actors[kind]

    def _gone(self, exc: BaseException, what: str = "a task") -> str:
        """Why the cluster gave no result. The scheduler went away: say so once, and close
        the client at once (no waiting for reconnection while other threads submit)."""
        why = getattr(exc, "reason", None) or " ".join(str(exc).split()) or type(exc).__name__
        # A closed connection (Dask's CommClosedError is an OSError) is the scheduler gone,
        # though the client may not know it yet
        if not isinstance(exc, OSError) and self._still_connected():
            return f"the Dask scheduler at {self.address} cancelled {what} ({why})"
        with self._lock:
            if not self.lost:
                self.lost = f"lost the Dask scheduler at {self.address} ({why})"
                with contextlib.suppress(Exception):
                    self.client.close(timeout=2)
        return self.lost

    def _still_connected(self, seconds: float = 1.0) -> bool:
        """Whether the client still has its scheduler after a moment: when the scheduler
        dies, its futures can fail before the client sees the connection go."""
        deadline = time.monotonic() + seconds
        while self.client.status == "running" and time.monotonic() < deadline:
            time.sleep(0.05)
        return self.client.status == "running"

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.client.close(timeout=5)
        if self._local is not None:
            with contextlib.suppress(Exception):
                self._local.close(timeout=10)


@contextlib.contextmanager
def open_cluster(
    text: str | None, show: bool = True, programs: tuple[str, str] = ("convert", "simulate")
) -> Iterator[Cluster | None]:
    """The cluster ``--cluster text`` names, ready (workers, their plugin running
    ``programs``), closed at the end; None without ``--cluster``. Its address and dashboard
    go to stderr."""
    if text is None:
        yield None
        return
    address = parse_address(text)
    cluster = _start_local(address.workers) if address.local else _connect(address.text)
    try:
        _prepare(cluster, programs, ignore_interrupt=address.local, show=show)
        if show:
            click.echo(cluster.describe(), err=True)
        yield cluster
    finally:
        cluster.close()


def _start_local(workers: int) -> Cluster:
    import dask
    from distributed import Client, LocalCluster

    _quiet_dask_logs()
    dask.config.set(LOCAL_CONFIG)
    with _interrupts_ignored():  # inherited by the workers: see _interrupts_ignored
        local = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",  # a free port: never a clash with another cluster
            silence_logs=logging.CRITICAL,
        )
    return Cluster(Client(local), local.scheduler_address, local)


@contextlib.contextmanager
def _interrupts_ignored() -> Iterator[None]:
    """SIGINT ignored while a local cluster's worker processes start. They share the
    terminal's process group, so Ctrl-C reached them too: they died mid-task and the GP
    process, stopping as after Ctrl-C, waited on their tasks. An ignored signal stays
    ignored in a spawned process (and Python then installs no KeyboardInterrupt), so Ctrl-C
    is the GP process's alone, as with the local pool's servers (their own process group)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _connect(address: str) -> Cluster:
    from distributed import Client

    _quiet_dask_logs()
    try:
        client = Client(address, timeout=CONNECT_SECONDS)
    except (OSError, TimeoutError) as exc:
        raise GPError(
            f"--cluster {address}: cannot reach a Dask scheduler there ({exc}); start one "
            "with `dask scheduler`, or use --cluster local:N"
        ) from None
    return Cluster(client, address)


def _quiet_dask_logs() -> None:
    """No Dask log lines here (a lost connection's retries, say): what goes wrong is
    reported by the command, in one line; the scheduler and the workers keep their logs."""
    for name in [*logging.root.manager.loggerDict, "distributed"]:
        if name.split(".")[0] == "distributed":
            logging.getLogger(name).setLevel(logging.CRITICAL)


def _prepare(
    cluster: Cluster, programs: tuple[str, str], ignore_interrupt: bool, show: bool = True
) -> None:
    """Wait for a worker (saying so, when there is none yet), then give every worker (now
    and later) its programs; a local cluster's workers (a restarted one too) ignore SIGINT,
    which is the GP process's."""
    from gp.cluster.worker import ProgramsPlugin

    if show and not cluster.client.nthreads():
        click.echo(
            f"waiting for a worker of the Dask scheduler at {cluster.address} "
            f"(up to {WORKER_SECONDS:g} s)",
            err=True,
        )
    try:
        cluster.client.wait_for_workers(1, timeout=WORKER_SECONDS)
    except TimeoutError:
        raise GPError(
            f"the Dask scheduler at {cluster.address} has no worker after "
            f"{WORKER_SECONDS:g} s: start some with `dask worker {cluster.address}`"
        ) from None
    try:
        cluster.client.register_plugin(ProgramsPlugin(programs, ignore_interrupt))
    except GPError as exc:
        raise GPError(f"a worker of {cluster.address} cannot run the programs: {exc}") from None


def with_cluster_workers(params: Params, cluster: Cluster | None) -> Params:
    """On a cluster, ``workers`` 0 (not given) becomes :meth:`Cluster.in_flight`, the
    evaluations in flight (twice its threads)."""
    if cluster is None or params.workers:
        return params
    return params.replace(workers=cluster.in_flight())
