"""Evaluating one individual, as the thesis's Figure 11: through files and two programs.

``ind-000123.sexpr`` --convert--> ``ind-000123.py`` --simulate--> ``ind-000123.json``, the
fitness read back from the JSON file. Anything that goes wrong (a non-zero exit, a time-out,
no result file, a non-finite fitness) gives the run's worst fitness and a failure message;
it never raises.

:class:`FileEvaluator` is the :class:`gp.engine.jobs.Evaluator` of a local run; it can fly
other simulate command lines on its servers too (:class:`ProgramEvaluator`: the best's
validation).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

from gp.engine.jobs import Evaluator, Job, Result
from gp.engine.objectives import from_report
from gp.evaluation.pool import GRACE, close_all, make_pool
from gp.evaluation.programs import Answer
from gp.params import Params
from gp.params_check import fitness_terms
from gp.simulate_command import simulate_args, split_settings
from primitives.atomic_write import write_atomically
from primitives.individual import individual_text

Call = Callable[[list[str]], Answer]  # one command line of a program: ServerPool.run


class ProgramEvaluator(Evaluator, Protocol):
    """An evaluator of the real programs (local or a cluster's), which flies any simulate
    command line where it flies its evaluations."""

    def fly(self, args: list[str], timeout: float) -> Answer:
        """One simulate command line, answered as :class:`gp.evaluation.programs.Answer`."""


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
        self.threads: int | None = 2 * workers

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
    """Figure 11 in ``directory``: write the trees, ``convert`` them, ``simulate`` the module,
    read the fitness. The one copy of the sequence: a local run calls it in the run's
    ``individuals/``, a cluster's worker (:mod:`gp.cluster.worker`) in a folder of its own."""
    start = time.monotonic()
    sexpr, controller, report = individual_files(directory, job.evaluation)
    try:
        write_atomically(sexpr, individual_text(job.trees))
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
        objectives = from_report(data, params.objective_names)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return _failure(f"simulate wrote no usable {report.name}: {exc}", start, params)
    if not math.isfinite(fitness):
        return _failure(f"simulate reported a non-finite fitness {fitness}", start, params)
    return Result(fitness, time.monotonic() - start, call_seconds, objectives=objectives)


TIMED_OUT_CAUSE = (
    "likely cause: a machine too busy, or a simulation too long, for timeout = {:g} s "
    "(raise --timeout; the run's own compile of simulate's kernels never counts, but a "
    "cluster worker's first flight on a new machine compiles them, 1-2 minutes)"
)


def _failed(program: str, answer: Answer, start: float, params: Params) -> Result:
    why = "timed out" if answer.timed_out else f"exit {answer.exit}"
    cause = "\n" + TIMED_OUT_CAUSE.format(params.timeout) if answer.timed_out else ""
    message = f"{program} failed ({why}):\n{answer.stderr.rstrip()}{cause}"
    return _failure(message, start, params)


def _failure(message: str, start: float, params: Params) -> Result:
    return Result(params.worst_fitness, time.monotonic() - start, 0.0, message)


def simulate_settings(params: Params) -> tuple[str, ...]:
    """The run's ``--set``s of simulate: its simulate_settings, its roles and its fitness
    terms if any."""
    roles = (f"roles={','.join(map(str, params.roles))}",) if params.roles else ()
    terms = tuple(f"{k}={v!r}" for k, v in fitness_terms(params.fitness_terms).items())
    return split_settings(params.simulate_settings) + roles + terms


def evaluation_args(
    controller: Path | None, params: Params, seed: int, out: Path | None
) -> list[str]:
    """The ``simulate`` command line (without the program) of one evaluation; ``controller``
    None: the same line with ``--describe``, which checks it without flying."""
    return simulate_args(
        controller,
        map_name=params.map,
        seed=seed,
        trials=params.trials,
        vehicles=params.vehicles,
        time=params.time,
        max_speed=params.max_speed or None,
        settings=simulate_settings(params),
        out=out,
    )
