"""Evaluating one individual, as the thesis's Figure 11: through files and two programs.

``ind-000123.sexpr`` --convert--> ``ind-000123.py`` --simulate--> ``ind-000123.json``, the
fitness read back from the JSON file. Anything that goes wrong (a non-zero exit, a time-out,
no result file, a non-finite fitness) gives the run's worst fitness and a failure message;
it never raises.

The engine sees only the :class:`Evaluator` protocol, so tests can put an in-process
function of the tree behind it (:class:`FunctionEvaluator`).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from gp.engine.objectives import from_report
from gp.engine.tree import Tree, to_sexpr
from gp.evaluation.pool import GRACE, close_all, make_pool
from gp.evaluation.programs import Answer
from gp.params import Params
from gp.simulate_command import simulate_args, split_settings
from primitives.atomic_write import write_atomically

SEED_RANGE = 2**31 - 2**16  # seeds S .. S + trials - 1 stay below 2**31


def evaluation_seed(run_seed: int, evaluation: int) -> int:
    """The ``simulate --seed`` of evaluation number ``evaluation`` (0-based) of a run:
    ``SeedSequence([run_seed, evaluation]).generate_state(1)[0] % (2**31 - 2**16)``."""
    state = np.random.SeedSequence([run_seed, evaluation]).generate_state(1)[0]
    return int(state) % SEED_RANGE


@dataclass(frozen=True)
class Job:
    """One evaluation to do: its number in the run, the tree, the simulation seed."""

    evaluation: int
    tree: Tree
    seed: int
    origin: str = "init"  # the operator that bred it


@dataclass(frozen=True)
class Result:
    fitness: float
    seconds: float = 0.0  # wall time of the whole evaluation, waits for a free server aside
    sim_seconds: float = 0.0  # wall time of the simulate call (simulate reports no time)
    failure: str = ""  # empty when the evaluation worked
    objectives: tuple[float, ...] = ()  # gp.engine.objectives.NAMES, mean of the trials; () if none

    @property
    def ok(self) -> bool:
        return not self.failure


class Evaluator(Protocol):
    def evaluate(self, job: Job) -> Result:
        """Never raises: a failure is a Result with the worst fitness and a message."""

    def close(self, now: bool = False) -> None:
        """Release what it holds; ``now``: the run is being interrupted, so programs still
        at work are killed rather than waited for."""


def threads_for(evaluator: Evaluator, params: Params) -> int:
    """How many evaluations the engine hands ``evaluator`` at once: its ``threads`` if it
    says, else one per worker."""
    return int(getattr(evaluator, "threads", params.worker_count))


class FunctionEvaluator:
    """In-process evaluation by ``fitness(tree, seed)``; for tests and experiments."""

    def __init__(self, fitness: Callable[[Tree, int], float]) -> None:
        self.fitness = fitness

    def evaluate(self, job: Job) -> Result:
        return Result(float(self.fitness(job.tree, job.seed)))

    def close(self, now: bool = False) -> None:
        pass


Call = Callable[[list[str]], Answer]  # one command line of a program: ServerPool.run


class FileEvaluator:
    """Evaluation through the real ``convert`` and ``simulate`` programs and files."""

    def __init__(
        self, directory: Path, params: Params, programs: tuple[str, str] = ("convert", "simulate")
    ) -> None:
        self.directory = directory.absolute()  # the servers may not share our cwd
        self.params = params
        workers, timeout = params.worker_count, params.timeout
        self.convert = make_pool(programs[0], workers, timeout, params.pipeline)
        self.simulate = make_pool(programs[1], workers, timeout, params.pipeline)
        # two evaluations a worker: the next one writes and converts while this one flies,
        # so a simulate server finds its next module ready (the pools keep workers servers)
        self.threads = 2 * workers

    def evaluate(self, job: Job) -> Result:
        return evaluate_in(self.directory, job, self.params, self.convert.run, self.simulate.run)

    def fly(self, args: list[str], timeout: float) -> Answer:
        """One simulate command line on the run's servers (the best's validation trials)."""
        return self.simulate.run(args, timeout)

    def close(self, now: bool = False) -> None:
        close_all([self.convert, self.simulate], grace=0.0 if now else GRACE)


def individual_files(directory: Path, evaluation: int) -> tuple[Path, Path, Path]:
    """The ``.sexpr``, ``.py`` and ``.json`` files of evaluation ``evaluation``."""
    stem = directory / f"ind-{evaluation:06d}"
    return stem.with_suffix(".sexpr"), stem.with_suffix(".py"), stem.with_suffix(".json")


def evaluate_in(directory: Path, job: Job, params: Params, convert: Call, simulate: Call) -> Result:
    """Figure 11 in ``directory``: write the tree, ``convert`` it, ``simulate`` the module,
    read the fitness. The one copy of the sequence: a local run calls it in the run's
    ``individuals/``, a cluster's worker (:mod:`gp.cluster.worker`) in a folder of its own."""
    start = time.monotonic()
    sexpr, controller, report = individual_files(directory, job.evaluation)
    try:
        write_atomically(sexpr, to_sexpr(job.tree) + "\n")
        for stale in (controller, report):  # from before a resume: must not count
            stale.unlink(missing_ok=True)
    except OSError as exc:
        return _failure(f"cannot write {exc.filename}: {exc.strerror}", start, params)
    converted, start = _waits_aside(convert, [str(sexpr), "-o", str(controller)], start)
    if not converted.ok:
        return _failed("convert", converted, start, params)
    args = evaluation_args(controller, params, job.seed, report)
    simulated, start = _waits_aside(simulate, args, start)
    if not simulated.ok:
        return _failed("simulate", simulated, start, params)
    return _read(report, start, simulated.seconds, params)


def _waits_aside(call: Call, args: list[str], start: float) -> tuple[Answer, float]:
    """The call's answer, and ``start`` moved on by the time the call waited for a free
    server (two evaluations a worker share its servers): an evaluation's seconds are
    its own work."""
    before = time.monotonic()
    answer = call(args)
    waited = max(0.0, time.monotonic() - before - answer.seconds)
    return answer, start + waited


def _read(report: Path, start: float, call_seconds: float, params: Params) -> Result:
    try:
        data = json.loads(report.read_text())
        fitness = float(data["fitness"])
        objectives = from_report(data)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return _failure(f"simulate wrote no usable {report.name}: {exc}", start, params)
    if not math.isfinite(fitness):
        return _failure(f"simulate reported a non-finite fitness {fitness}", start, params)
    return Result(fitness, time.monotonic() - start, call_seconds, objectives=objectives)


def _failed(program: str, answer: Answer, start: float, params: Params) -> Result:
    why = "timed out" if answer.timed_out else f"exit {answer.exit}"
    return _failure(f"{program} failed ({why}):\n{answer.stderr.rstrip()}", start, params)


def _failure(message: str, start: float, params: Params) -> Result:
    return Result(params.worst_fitness, time.monotonic() - start, 0.0, message)


def evaluation_args(controller: Path, params: Params, seed: int, out: Path | None) -> list[str]:
    """The ``simulate`` command line (without the program) of one evaluation."""
    return simulate_args(
        controller,
        map_name=params.map,
        seed=seed,
        trials=params.trials,
        vehicles=params.vehicles,
        time=params.time,
        max_speed=params.max_speed or None,
        settings=split_settings(params.simulate_settings),
        out=out,
    )
