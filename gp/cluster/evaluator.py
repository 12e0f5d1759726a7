"""A GP run's evaluations on a Dask cluster, its files written here as a local run writes them.

Each evaluation is a call of this process's actor on a worker
(:class:`gp.cluster.worker.Evaluations`, :mod:`gp.cluster.actors`), or, if that fails, a task
(:func:`gp.cluster.worker.evaluate_task`): the worker runs Figure 11 in a folder of its own
and sends back the ``.sexpr``, ``.py`` and ``.json``; this side writes them into the run's
``individuals/`` (atomically, only once the evaluation is done, so one made again on another
worker is never written twice) and returns the worker's result. Paths of the worker's folder
in what came back (the JSON's ``controller``, a program's message) are replaced by the run's
own, so the files are the ones a local run writes.

A failed evaluation (convert or simulate failing) is a result with the worst fitness, as
locally; a cluster that cannot evaluate at all (its scheduler gone) is a GPError that stops
the run, whose checkpoint ``gp evolve --resume`` goes on from, on the cluster or locally.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from gp.cluster.client import Cluster
from gp.cluster.worker import (
    Evaluated,
    Evaluations,
    EvaluationTask,
    evaluate_task,
    local_paths,
    localise,
    ship,
)
from gp.engine.jobs import Job, Result
from gp.errors import GPError
from gp.evaluation.individual import FileEvaluator, ProgramEvaluator, individual_files
from gp.evaluation.programs import Answer, command_name
from gp.params import Params
from primitives.atomic_write import write_atomically


class ClusterEvaluator:
    """The :class:`gp.engine.jobs.Evaluator` of a run whose ``individuals/`` is
    ``directory``."""

    threads: int | None = None  # one evaluation in flight per worker of the run's params

    def __init__(self, cluster: Cluster, directory: Path, params: Params) -> None:
        self.cluster = cluster
        self.directory = directory.absolute()
        self.params = params
        self.map_file = ship(params.map)  # no shared file system: a map file goes along
        self.actors = cluster.actors(Evaluations)

    def evaluate(self, job: Job) -> Result:
        task = EvaluationTask(job, self.params, self.map_file)
        what, key = f"evaluation {job.evaluation}", f"evaluate-{job.evaluation:06d}"
        try:
            done = self.actors.call(
                "evaluate", task, lambda: self.cluster.run(evaluate_task, task, key, what)
            )
        except GPError as exc:
            raise GPError(
                f"{exc}; the run stopped at its last checkpoint: go on with "
                f"{command_name('gp')} evolve --resume {self.directory.parent} (on a cluster "
                "or locally)"
            ) from None
        return self.keep(job, done)

    def keep(self, job: Job, done: Evaluated) -> Result:
        """Write what a worker sent into ``individuals/``; the result, in local terms."""
        pairs = local_paths(done.folder, [self.map_file], str(self.directory))
        files = individual_files(self.directory, job.evaluation)
        for path, text in zip(files, done.files, strict=True):
            if text is None:
                path.unlink(missing_ok=True)  # as locally: no stale file of a resumed run
            else:
                write_atomically(path, localise(text, pairs, as_json=path.suffix == ".json"))
        return dataclasses.replace(done.result, failure=localise(done.result.failure, pairs))

    def fly(self, args: list[str], timeout: float) -> Answer:
        """One simulate command line on a worker (the best's validation trials)."""
        from gp.cluster.simulate import RemoteSimulate

        return RemoteSimulate(self.cluster, timeout)(args)

    def close(self, now: bool = False) -> None:
        pass  # the cluster belongs to the command that opened it


def evaluator_for(directory: Path, params: Params, cluster: Cluster | None) -> ProgramEvaluator:
    """The evaluator of a run whose ``individuals/`` is ``directory``: the local programs'
    (:class:`gp.evaluation.individual.FileEvaluator`), or the cluster's."""
    if cluster is None:
        return FileEvaluator(directory, params)
    return ClusterEvaluator(cluster, directory, params)
