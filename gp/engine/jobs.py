"""What the loop asks of an evaluator: a :class:`Job` in, a :class:`Result` out.

The engine sees only the :class:`Evaluator` protocol: the real programs stand behind it
(:mod:`gp.evaluation.individual`, :mod:`gp.cluster.evaluator`), or an in-process function
of the tree (:class:`FunctionEvaluator`) in tests and experiments.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from gp.engine.tree import Trees

SEED_RANGE = 2**31 - 2**16  # seeds S .. S + trials - 1 stay below 2**31


def evaluation_seed(run_seed: int, evaluation: int) -> int:
    """The ``simulate --seed`` of evaluation number ``evaluation`` (0-based) of a run:
    ``SeedSequence([run_seed, evaluation]).generate_state(1)[0] % (2**31 - 2**16)``."""
    state = np.random.SeedSequence([run_seed, evaluation]).generate_state(1)[0]
    return int(state) % SEED_RANGE


@dataclass(frozen=True)
class Inherited:
    """What a copy takes from its parent instead of flying (ECJ: docs/model.md §9)."""

    fitness: float
    seed: int  # the seed of the flight that gave that fitness
    objectives: tuple[float, ...] = ()


@dataclass(frozen=True)
class Job:
    """One evaluation to do: its number in the run, the trees, the simulation seed; and
    whether it flies (else it takes its parent's figures, or its program's mean)."""

    evaluation: int
    trees: Trees
    seed: int
    origin: str = "init"  # the operator that bred it
    flies: bool = True
    inherited: Inherited | None = None  # a copy's parent's figures (when it does not fly)


@dataclass(frozen=True)
class Result:
    fitness: float
    seconds: float = 0.0  # wall time of the whole evaluation, waits for a free server aside
    sim_seconds: float = 0.0  # wall time of the simulate call (simulate reports no time)
    failure: str = ""  # empty when the evaluation worked
    objectives: tuple[float, ...] = ()  # gp.engine.objectives.NAMES, mean of the trials; ()

    @property
    def ok(self) -> bool:
        return not self.failure


class Evaluator(Protocol):
    # how many evaluations the loop hands it at once; None: one per worker of the run
    threads: int | None

    def evaluate(self, job: Job) -> Result:
        """Never raises: a failure is a Result with the worst fitness and a message."""

    def close(self, now: bool = False) -> None:
        """Release what it holds; ``now``: the run is being interrupted, so programs still
        at work are killed rather than waited for."""


class FunctionEvaluator:
    """In-process evaluation by ``fitness(trees, seed)``; for tests and experiments."""

    threads: int | None = None

    def __init__(self, fitness: Callable[[Trees, int], float]) -> None:
        self.fitness = fitness

    def evaluate(self, job: Job) -> Result:
        return Result(float(self.fitness(job.trees, job.seed)))

    def close(self, now: bool = False) -> None:
        pass
