"""What runs on a Dask worker: its programs (a plugin) and the two kinds of task.

:class:`ProgramsPlugin` gives each worker, when it joins, a ``convert --serve`` and a
``simulate --serve`` pool sized to its threads (:class:`gp.evaluation.pool.ServerPool`, started when
first needed, closed with the worker) and a scratch folder. A task never assumes a shared
file system: it writes what it is sent into a folder of its own, runs the programs there
and sends back the files' contents.

- :func:`evaluate_task`: one GP evaluation, Figure 11 by
  :func:`gp.evaluation.individual.evaluate_in` (the same code as a local run), answered
  with the ``.sexpr``, ``.py`` and ``.json``;
- :func:`encounter_task`: one encounter of a coevolution run (gp coevolve), by
  :func:`gp.evaluation.encounters.fly_in` (the local run's code), answered with the judged
  side's fitness alone and the encounter's ``.sexpr``, ``.py`` and ``.json``;
- :func:`simulate_task`: one ``simulate`` command line (gp compare's chunks of trials).

:class:`Evaluations` is the same evaluation (and encounter) as a Dask actor's method, which
the GP process calls on the worker without the scheduler in between
(:mod:`gp.cluster.actors`); its calls run in the plugin's threads, two per worker thread,
as a local worker's do.
"""

from __future__ import annotations

import asyncio
import dataclasses
import functools
import json
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from distributed import WorkerPlugin, get_worker

from gp.engine.coevolution import Encounter, Flight
from gp.engine.jobs import Job, Result
from gp.evaluation.encounters import fly_in
from gp.evaluation.individual import Call, evaluate_in, individual_files
from gp.evaluation.pool import ServerPool, close_all
from gp.evaluation.programs import Answer, ProcessPool
from gp.params import Params
from gp.simulate_command import is_map_name
from primitives.lifeline import process_alive

PLUGIN = "swarm-gp-programs"
SERVER_TIMEOUT = 300.0  # a call's own timeout (the run's --timeout) is always given
SCRATCH = "swarm-gp-"  # a worker's scratch folder: swarm-gp-PID-RANDOM
CALLS_PER_THREAD = 2  # an actor's calls at once per worker thread: the next converts meanwhile
_T = TypeVar("_T")  # what a flight in the scratch folder gives: a Result or a Flight


@dataclass(frozen=True)
class Shipped:
    """A file a task needs (a controller module, a map), sent as text: ``local`` is its path
    on the GP machine, ``name`` the file name it gets on the worker."""

    local: str
    name: str
    text: str

    def place(self, folder: Path) -> Path:
        path = folder / "shipped" / self.name
        path.parent.mkdir(exist_ok=True)
        path.write_text(self.text)
        return path


def ship(value: str) -> Shipped | None:
    """``value`` (a ``--map`` or a controller) as a file to send, if it names one: an
    existing file's path. Names simulate ships (``baseline``, ``handcoded``: plain words,
    :func:`gp.simulate_command.is_map_name`) stay names."""
    path = Path(value)
    if not is_map_name(value) and path.is_file():
        return Shipped(str(path.absolute()), path.name, path.read_text())
    return None


def local_paths(
    folder: str, shipped: list[Shipped | None], local: str | None = None
) -> list[tuple[str, str]]:
    """(worker path, local path) pairs: the shipped files', then the worker's folder's
    (as ``local``, if given)."""
    pairs = [(str(Path(folder) / "shipped" / s.name), s.local) for s in shipped if s]
    return pairs + ([(folder, local)] if local is not None else [])


def localise(text: str, pairs: list[tuple[str, str]], as_json: bool = False) -> str:
    """``text`` with each worker path replaced by its local one (as JSON strings in JSON).

    >>> localise('{"controller": "/w/ind.py"}', [("/w", "/run/individuals")], as_json=True)
    '{"controller": "/run/individuals/ind.py"}'
    """
    for worker, local in pairs:
        if as_json:
            worker, local = json.dumps(worker)[1:-1], json.dumps(local)[1:-1]
        text = text.replace(worker, local)
    return text


@dataclass(frozen=True)
class EvaluationTask:
    job: Job
    params: Params
    map_file: Shipped | None = None  # params.map, when it is a map file


@dataclass(frozen=True)
class Evaluated:
    """An evaluation done on a worker: its result and its three files' contents (None for a
    file the evaluation did not make), and the worker's folder they were made in."""

    result: Result
    files: tuple[str | None, str | None, str | None]
    folder: str


@dataclass(frozen=True)
class EncounterTask:
    encounter: Encounter
    params: Params  # the run's, at the encounter's trials
    map_file: Shipped | None = None  # params.map, when it is a map file


@dataclass(frozen=True)
class Encountered:
    """An encounter flown on a worker: its flight (the judged side's figure alone, the
    other NaN), its three files' contents (None for one not made) and the worker's folder."""

    flight: Flight
    files: tuple[str | None, str | None, str | None]
    folder: str


@dataclass(frozen=True)
class SimulateTask:
    args: list[str]
    shipped: dict[int, Shipped]  # argument index -> the file it names
    timeout: float


class ProgramsPlugin(WorkerPlugin):
    """A worker's long-lived program servers and scratch folder, for all its tasks."""

    name = PLUGIN
    idempotent = True  # a second client (another run of a multirun) keeps the servers

    def __init__(
        self, programs: tuple[str, str] = ("convert", "simulate"), ignore_interrupt: bool = False
    ) -> None:
        self.programs = dict(zip(("convert", "simulate"), programs, strict=True))
        self.ignore_interrupt = ignore_interrupt  # a local cluster's worker: Ctrl-C is not ours

    def setup(self, worker: Any) -> None:
        if self.ignore_interrupt and threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        threads, programs = worker.state.nthreads, self.programs.items()
        self.servers = {r: ServerPool(p, threads, SERVER_TIMEOUT) for r, p in programs}
        self.processes = {r: ProcessPool(p, threads, SERVER_TIMEOUT) for r, p in programs}
        self.calls_pool = ThreadPoolExecutor(CALLS_PER_THREAD * threads, "swarm-gp-call")
        root = _scratch_root()
        _remove_orphaned_scratch(Path(root or tempfile.gettempdir()))
        self.scratch = Path(tempfile.mkdtemp(prefix=f"{SCRATCH}{os.getpid()}-", dir=root))

    def calls(self, params: Params) -> tuple[Call, Call]:
        """convert's and simulate's calls for a run's pipeline and timeout."""
        pools = self.servers if params.pipeline == "serve" else self.processes
        convert, simulate = pools["convert"], pools["simulate"]
        timeout = params.timeout
        return (
            functools.partial(convert.run, timeout=timeout),
            functools.partial(simulate.run, timeout=timeout),
        )

    def teardown(self, worker: Any) -> None:
        self.calls_pool.shutdown(wait=False, cancel_futures=True)
        close_all(list(self.servers.values()))
        shutil.rmtree(self.scratch, ignore_errors=True)


def _remove_orphaned_scratch(root: Path) -> None:
    """The scratch folders of workers that died without their teardown (SIGKILL, a lost
    scheduler): in /dev/shm they hold memory until the machine restarts."""
    for folder in root.glob(f"{SCRATCH}*-*"):
        pid = folder.name[len(SCRATCH) :].split("-", 1)[0]
        if pid.isdigit() and folder.stat().st_uid == os.getuid() and not process_alive(int(pid)):
            shutil.rmtree(folder, ignore_errors=True)


def _scratch_root() -> str | None:
    """Memory (/dev/shm) where there is some: the files live only until sent back."""
    shm = "/dev/shm"
    return shm if os.path.isdir(shm) and os.access(shm, os.W_OK) else None


def _programs() -> ProgramsPlugin:
    plugin = get_worker().plugins.get(PLUGIN)
    if not isinstance(plugin, ProgramsPlugin) or not hasattr(plugin, "servers"):
        raise RuntimeError(f"this worker has no {PLUGIN} plugin set up (see its log)")
    return plugin


class Evaluations:
    """A GP process's actor on this worker: :func:`evaluate_task`, called directly."""

    def __init__(self) -> None:
        self.programs = _programs()  # now, in the task that makes the actor

    async def evaluate(self, task: EvaluationTask) -> Evaluated:
        """The evaluation in one of the plugin's threads (the worker's event loop goes on)."""
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(self.programs.calls_pool, _evaluate, self.programs, task)

    async def fly(self, task: EncounterTask) -> Encountered:
        """The encounter in one of the plugin's threads (the worker's event loop goes on)."""
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(self.programs.calls_pool, _fly, self.programs, task)


def evaluate_task(task: EvaluationTask) -> Evaluated:
    """One evaluation in a folder of this worker's; the folder is gone when it returns."""
    return _evaluate(_programs(), task)


def _evaluate(programs: ProgramsPlugin, task: EvaluationTask) -> Evaluated:
    def flown(folder: Path, params: Params) -> Result:
        return evaluate_in(folder, task.job, params, *programs.calls(params))

    result, files, name = _in_scratch(programs, task.params, task.map_file, task.job.evaluation,
                                      flown)  # fmt: skip
    return Evaluated(result, files, name)


def encounter_task(task: EncounterTask) -> Encountered:
    """One encounter in a folder of this worker's; the folder is gone when it returns."""
    return _fly(_programs(), task)


def _fly(programs: ProgramsPlugin, task: EncounterTask) -> Encountered:
    def flown(folder: Path, params: Params) -> Flight:
        return fly_in(folder, task.encounter, params, *programs.calls(params))

    flight, files, name = _in_scratch(programs, task.params, task.map_file,
                                      task.encounter.number, flown)  # fmt: skip
    return Encountered(flight, files, name)


def _in_scratch(
    programs: ProgramsPlugin,
    params: Params,
    map_file: Shipped | None,
    number: int,
    flown: Callable[[Path, Params], _T],
) -> tuple[_T, tuple[str | None, str | None, str | None], str]:
    """``flown`` in a folder of this worker's (the map file placed there first), and the
    three files it left for individual ``number``; the folder is gone when it returns."""
    with tempfile.TemporaryDirectory(dir=programs.scratch) as name:
        folder = Path(name)
        if map_file is not None:
            params = dataclasses.replace(params, map=str(map_file.place(folder)))
        outcome = flown(folder, params)
        sexpr, controller, report = individual_files(folder, number)
        files = (_text(sexpr), _text(controller), _text(report))
    return outcome, files, name


def simulate_task(task: SimulateTask) -> tuple[Answer, str]:
    """One simulate command line, the files it names placed here; the answer and folder."""
    programs = _programs()
    with tempfile.TemporaryDirectory(dir=programs.scratch) as name:
        args = list(task.args)
        for index, shipped in task.shipped.items():
            args[index] = str(shipped.place(Path(name)))
        answer = programs.servers["simulate"].run(args, timeout=task.timeout)
    return answer, name


def _text(path: Path) -> str | None:
    return path.read_text() if path.is_file() else None
