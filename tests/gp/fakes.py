"""Shared helpers of the GP engine's tests: small parameters and a fake evaluator."""

import dataclasses
import random
import threading
import time

from gp.engine.jobs import FunctionEvaluator, Job, Result
from gp.engine.tree import trees_depth, trees_size
from gp.params import Params


def toy_fitness(trees, seed):
    """A fitness landscape with a known optimum: individuals of size 21, shallow ones first."""
    return abs(trees_size(trees) - 21) + trees_depth(trees) / 10 + (seed % 7) / 100


class CountingEvaluator(FunctionEvaluator):
    """toy_fitness, finishing in a scrambled order (random sleeps), counting calls."""

    def __init__(self, jitter=0.0, fail_every=0):
        super().__init__(toy_fitness)
        self.calls = []
        self.lock = threading.Lock()
        self.jitter = jitter
        self.fail_every = fail_every

    def evaluate(self, job: Job) -> Result:
        with self.lock:
            self.calls.append(job.evaluation)
        if self.jitter:
            time.sleep(random.Random(job.evaluation).random() * self.jitter)
        if self.fail_every and job.evaluation % self.fail_every == 3:
            raise RuntimeError(f"broken evaluation {job.evaluation}")
        return super().evaluate(job)


def toy_objectives(trees, seed):
    """Four objectives (crashes, C, D, targets reached) that pull apart: no individual is
    best at all of them, so fronts have several members."""
    nodes, levels = trees_size(trees), trees_depth(trees)
    return (
        float(nodes % 7),
        abs(nodes - 15) + (seed % 5) / 10,
        levels * 10.0 + (seed % 3),
        float(min(nodes, 30)),
    )


class ObjectiveEvaluator(CountingEvaluator):
    """CountingEvaluator whose results carry toy_objectives too (as simulate's report)."""

    def evaluate(self, job: Job) -> Result:
        result = super().evaluate(job)
        return dataclasses.replace(result, objectives=toy_objectives(job.trees, job.seed))


def small_params():
    """A run of a few seconds with the fake evaluator."""
    return Params(population=20, evaluations=80, trials=1, workers=2)


# small_params() changes that switch on the options of issue 12: NSGA-II, islands, both;
# and of issue 22: individuals of several trees (with NSGA-II on islands: all at once)
MODES = {
    "nsga2": {"selection": "nsga2"},
    "islands": {"islands": 2, "population": 10, "migration_interval": 7, "migrants": 2},
    "nsga2-islands": {"selection": "nsga2", "islands": 3, "population": 8, "migrants": 1,
                      "migration_interval": 5},
    "nsga2-islands-trees": {"selection": "nsga2", "islands": 2, "population": 10,
                            "migrants": 1, "migration_interval": 7, "trees": 3,
                            "roles": (10, 5, 5)},
}  # fmt: skip
