"""Where simulate command lines fly (``gp compare``'s chunks of trials, a cluster run's
validation): local ``simulate --serve`` servers, or a Dask cluster's workers (``--cluster``).

On a cluster each chunk is a task (:func:`gp.cluster.worker.simulate_task`): the controller
module and a map file go to the worker as text (no shared file system), the worker's own
``simulate --serve`` flies them, and simulate's JSON comes back as its standard output, so
the comparison reads the very answer a local server gives, and its report is the same.
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator

from gp.cluster.client import Cluster, open_cluster
from gp.evaluation.individual import Call
from gp.evaluation.pool import ServerPool
from gp.evaluation.programs import Answer
from primitives.workers import worker_count


@contextlib.contextmanager
def simulator(
    cluster: str | None, workers: int | None, timeout: float
) -> Iterator[tuple[Call, int]]:
    """simulate's call and how many chunks go at once: ``workers``, by default the cores
    (on a cluster, twice its workers' threads: :meth:`gp.cluster.client.Cluster.in_flight`)."""
    if cluster is None:
        count = worker_count(workers)
        with ServerPool("simulate", count, timeout) as pool:
            yield pool.run, count
        return
    with open_cluster(cluster) as opened:
        assert opened is not None
        yield RemoteSimulate(opened, timeout), workers or opened.in_flight()


class RemoteSimulate:
    """One simulate command line on a worker, its files sent along."""

    def __init__(self, cluster: Cluster, timeout: float) -> None:
        self.cluster, self.timeout = cluster, timeout

    def __call__(self, args: list[str]) -> Answer:
        from gp.cluster.worker import SimulateTask, local_paths, localise, ship, simulate_task

        files = [0, args.index("--map") + 1] if "--map" in args else [0]  # controller, map
        shipped = {i: s for i in files if (s := ship(args[i])) is not None}
        task = SimulateTask(list(args), shipped, self.timeout)
        answer, folder = self.cluster.run(simulate_task, task, "simulate", f"simulate {args[0]}")
        pairs = local_paths(folder, list(shipped.values()))
        return dataclasses.replace(
            answer,
            stdout=localise(answer.stdout, pairs, as_json=True),
            stderr=localise(answer.stderr, pairs),
        )
