"""A run's evaluations sent straight to the workers (Dask actors), the scheduler behind them.

A task through the scheduler costs the machine about 8 ms of CPU (client, scheduler and
worker exchange some nine messages), more than a tenth of an evaluation's; a call of an
actor about 1.5 ms: the client sends it to the worker holding the actor and gets the answer
back. So this GP process keeps one :class:`gp.cluster.worker.Evaluations` actor on each
worker and calls the least busy one (fewest calls in flight per worker thread). The
workers are looked at again every ``REFRESH_SECONDS``: one that joins (a restarted one
too) gets an actor, one that left loses its own.

Dask does not move an actor whose worker dies, so a call that fails, for whatever reason,
is made again as an ordinary task through the scheduler (:meth:`gp.cluster.client.Cluster.run`),
which gives it the guarantees of any task: it runs on a live worker, and a lost scheduler
or a task that raises is the error it always is. The failed actor is dropped. A client
that has lost its scheduler calls no actor: the run stops, as it would without actors.
Results do not depend on which path an evaluation took.
"""

from __future__ import annotations

import itertools
import math
import threading
import time
from collections import Counter
from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")
REFRESH_SECONDS = 2.0  # how often the workers are looked at again (one scheduler call)
START_SECONDS = 20.0  # to make an actor on a worker, else that worker goes without


class Actors:
    """This client's actors of class ``kind``, one per worker of ``client``'s scheduler."""

    def __init__(self, client: Any, kind: type, token: str) -> None:
        self.client, self.kind, self.token = client, kind, token
        self._lock = threading.Lock()
        self._actors: dict[str, Any] = {}  # worker address -> actor
        self._threads: dict[str, int] = {}
        self._busy: Counter[str] = Counter()
        self._looked = -math.inf
        self._made = itertools.count()
        self.fallbacks = 0  # calls that went through the scheduler instead
        self._looked_once = threading.Event()  # the first calls wait for the first actors

    def call(self, method: str, argument: Any, fallback: Callable[[], T]) -> T:
        """``method(argument)`` of the least busy worker's actor, else ``fallback()``."""
        taken = self._take()
        if taken is not None:
            address, actor = taken
            try:
                return getattr(actor, method)(argument).result()
            except Exception:  # noqa: BLE001 - the scheduler's task says what it was, if anything
                self._drop(address, actor)
            finally:
                with self._lock:
                    self._busy[address] -= 1
        with self._lock:
            self.fallbacks += 1
        return fallback()

    def _take(self) -> tuple[str, Any] | None:
        if self.client.status != "running":
            return None
        with self._lock:
            due = time.monotonic() - self._looked > REFRESH_SECONDS
            if due:
                self._looked = time.monotonic()  # this thread looks; the others go on
        if due:
            try:
                self._refresh()
            finally:
                self._looked_once.set()
        self._looked_once.wait(START_SECONDS)
        with self._lock:
            if not self._actors:
                return None
            address = min(self._actors, key=lambda a: self._busy[a] / self._threads[a])
            self._busy[address] += 1
            return address, self._actors[address]

    def _refresh(self) -> None:
        """Actors for the workers there are now, none for those that left."""
        try:
            threads = dict(self.client.nthreads())
        except Exception:  # noqa: BLE001 - no scheduler: the fallback will say so
            threads = {}
        with self._lock:
            self._threads.update({a: max(1, n) for a, n in threads.items()})
            for address in [a for a in self._actors if a not in threads]:
                del self._actors[address]
            new = threads.keys() - self._actors.keys()
        for address in sorted(new):
            actor = self._start(address)
            if actor is not None:
                with self._lock:
                    self._actors[address] = actor

    def _start(self, address: str) -> Any:
        key = f"{self.kind.__name__.lower()}-{self.token}-{next(self._made)}"
        try:
            future = self.client.submit(
                self.kind, actor=True, workers=[address], allow_other_workers=False, key=key
            )
            return future.result(timeout=START_SECONDS)
        except Exception:  # noqa: BLE001 - the worker went or cannot: the others go on
            return None

    def _drop(self, address: str, actor: Any) -> None:
        with self._lock:
            if self._actors.get(address) is actor:
                del self._actors[address]
                self._looked = -math.inf  # a live worker gets a new actor at the next call
