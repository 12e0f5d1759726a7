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

A coevolution run's encounters (:class:`ClusterEncounters`, gp coevolve) go the same way:
the actor's ``fly`` (or the task :func:`gp.cluster.worker.encounter_task`) flies one on a
worker by the local run's code and sends back the judged side's fitness alone and the
encounter's files, which this side writes into the encounter's folder of the run.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from gp.cluster.client import Cluster
from gp.cluster.worker import (
    Encountered,
    EncounterTask,
    Evaluated,
    Evaluations,
    EvaluationTask,
    Shipped,
    encounter_task,
    evaluate_task,
    local_paths,
    localise,
    ship,
)
from gp.engine.coevolution import Encounter, EncounterEvaluator, Flight
from gp.engine.jobs import Job, Result
from gp.errors import GPError
from gp.evaluation.encounters import AtTrials, FileEncounters
from gp.evaluation.individual import FileEvaluator, ProgramEvaluator, individual_files
from gp.evaluation.programs import Answer, command_name
from gp.params import Params
from primitives.atomic_write import write_atomically


class _OnCluster:
    """What a run's work on the cluster holds: the cluster, the run's directory and
    parameters, its map file shipped along and the workers' actors."""

    threads: int | None = None  # one call in flight per worker of the run's params

    def __init__(self, cluster: Cluster, directory: Path, params: Params) -> None:
        self.cluster = cluster
        self.directory = directory.absolute()
        self.params = params
        self.map_file = ship(params.map)  # no shared file system: a map file goes along
        self.actors = cluster.actors(Evaluations)

    def close(self, now: bool = False) -> None:
        pass  # the cluster belongs to the command that opened it


class ClusterEvaluator(_OnCluster):
    """The :class:`gp.engine.jobs.Evaluator` of a run whose ``individuals/`` is
    ``directory``."""

    def evaluate(self, job: Job) -> Result:
        task = EvaluationTask(job, self.params, self.map_file)
        what, key = f"evaluation {job.evaluation}", f"evaluate-{job.evaluation:06d}"
        try:
            done = self.actors.call(
                "evaluate", task, lambda: self.cluster.run(evaluate_task, task, key, what)
            )
        except GPError as exc:
            raise stopped(exc, "evolve", self.directory.parent) from None
        return self.keep(job, done)

    def keep(self, job: Job, done: Evaluated) -> Result:
        """Write what a worker sent into ``individuals/``; the result, in local terms."""
        pairs = keep_files(self.directory, job.evaluation, done.folder, done.files, self.map_file)
        return dataclasses.replace(done.result, failure=localise(done.result.failure, pairs))

    def fly(self, args: list[str], timeout: float) -> Answer:
        """One simulate command line on a worker (the best's validation trials)."""
        from gp.cluster.simulate import RemoteSimulate

        return RemoteSimulate(self.cluster, timeout)(args)


class ClusterEncounters(_OnCluster):
    """The :class:`gp.engine.coevolution.EncounterEvaluator` of a coevolution run whose
    directory is ``directory``: each encounter flown on a worker, its files written into
    the encounter's folder here (as :class:`gp.evaluation.encounters.FileEncounters`
    writes them locally)."""

    def __init__(self, cluster: Cluster, directory: Path, params: Params) -> None:
        super().__init__(cluster, directory, params)
        self._params = AtTrials(params)

    def fly(self, encounter: Encounter) -> Flight:
        task = EncounterTask(encounter, self._params(encounter.trials), self.map_file)
        where = f"{encounter.folder}/{encounter.number}"
        what, key = f"encounter {where}", f"encounter-{where.replace('/', '-')}"
        try:
            done = self.actors.call(
                "fly", task, lambda: self.cluster.run(encounter_task, task, key, what)
            )
        except GPError as exc:
            raise stopped(exc, "coevolve", self.directory) from None
        return self.keep(encounter, done)

    def keep(self, encounter: Encounter, done: Encountered) -> Flight:
        """Write what a worker sent into the encounter's folder; the flight, in local terms."""
        folder = self.directory / encounter.folder
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            return Flight((0.0, 0.0), failure=f"cannot make {folder}: {exc.strerror}")
        pairs = keep_files(folder, encounter.number, done.folder, done.files, self.map_file)
        return dataclasses.replace(done.flight, failure=localise(done.flight.failure, pairs))


def keep_files(
    directory: Path,
    number: int,
    worker_folder: str,
    texts: tuple[str | None, str | None, str | None],
    map_file: Shipped | None,
) -> list[tuple[str, str]]:
    """Write the ``.sexpr``, ``.py`` and ``.json`` a worker made in ``worker_folder`` as
    ``directory``'s files of ``number``, its paths made local; the (worker, local) pairs."""
    pairs = local_paths(worker_folder, [map_file], str(directory))
    for path, text in zip(individual_files(directory, number), texts, strict=True):
        if text is None:
            path.unlink(missing_ok=True)  # as locally: no stale file of a resumed run
        else:
            write_atomically(path, localise(text, pairs, as_json=path.suffix == ".json"))
    return pairs


def stopped(exc: GPError, command: str, run: Path) -> GPError:
    """A cluster that cannot go on, said with the resume line of the run it stopped."""
    return GPError(
        f"{exc}; the run stopped at its last checkpoint: go on with "
        f"{command_name('gp')} {command} --resume {run} (on a cluster or locally)"
    )


def encounters_for(directory: Path, params: Params, cluster: Cluster | None) -> EncounterEvaluator:
    """The encounters' evaluator of a coevolution run in ``directory``: the local
    programs' (:class:`gp.evaluation.encounters.FileEncounters`), or the cluster's."""
    if cluster is None:
        return FileEncounters(directory, params)
    return ClusterEncounters(cluster, directory, params)


def evaluator_for(directory: Path, params: Params, cluster: Cluster | None) -> ProgramEvaluator:
    """The evaluator of a run whose ``individuals/`` is ``directory``: the local programs'
    (:class:`gp.evaluation.individual.FileEvaluator`), or the cluster's."""
    if cluster is None:
        return FileEvaluator(directory, params)
    return ClusterEvaluator(cluster, directory, params)
