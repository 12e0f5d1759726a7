"""Evaluations through the workers' actors on a real local cluster, and the scheduler behind
them when an actor's worker dies."""

import os
import random
import signal
import time

import pytest

from gp.cluster.actors import REFRESH_SECONDS
from gp.cluster.client import open_cluster
from gp.cluster.worker import Evaluations, EvaluationTask, evaluate_task
from gp.engine.steady_state import start
from gp.params import build
from gp.run.runner import execute, new_run
from tests.gp.dask_processes import until
from tests.gp.run.test_resume import best_of, rows_without_timing

SMALL = {"population": 6, "evaluations": 16, "trials": 2, "validation_trials": 0}
# a recon mission, NSGA-II on its coverage, the crashes and the fuel, a time term (issue 21)
MISSION = {
    "map": "recon-square",
    "primitive_set": "recon",
    "selection": "nsga2",
    "objectives": ("crashes", "coverage", "fuel"),
    "fitness_terms": "completion_time=10",
}


@pytest.fixture(scope="module")
def two_workers():
    with open_cluster("local:2", show=False) as cluster:
        yield cluster


def small(**more):
    return build("thesis-test5", options=SMALL | {"time": 10.0} | more)


@pytest.mark.parametrize(
    "more",
    [
        {},
        pytest.param({"trees": 2, "roles": (15, 5)}, marks=pytest.mark.slow, id="two-trees"),
        pytest.param(MISSION, marks=pytest.mark.slow, id="mission"),
    ],
)  # individuals of two trees (issue 22), a mission's objectives (issue 21): 6 s more each
@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_runs_evaluations_all_go_to_the_actors_and_give_the_local_run(
    tmp_path, two_workers, more
):
    params = small(workers=2, **more)
    local_dir, state = new_run(tmp_path / "local", params)
    execute(local_dir, params, state, show_progress=False)
    params = small(workers=4, **more)
    run_dir, state = new_run(tmp_path / "cluster", params)
    actors = two_workers.actors(Evaluations)
    before = actors.fallbacks
    execute(run_dir, params, state, show_progress=False, cluster=two_workers)
    assert actors.fallbacks == before  # not one through the scheduler
    assert sorted(actors._actors) == sorted(two_workers.client.nthreads())  # one per worker
    assert rows_without_timing(run_dir.path) == rows_without_timing(local_dir.path)
    assert best_of(run_dir.path) == best_of(local_dir.path)
    if "trees" in more:
        assert (run_dir.path / "best.sexpr").read_text().startswith("Tree 0:\n")
    if "objectives" in more:
        header = (run_dir.path / "evolution.csv").read_text().splitlines()[0]
        assert ",crashes,coverage,fuel," in header


@pytest.mark.slow  # a worker killed and restarted by its nanny: about 10 s
def test_a_call_whose_worker_died_is_made_again_through_the_scheduler(two_workers):
    task = EvaluationTask(start(small(), random.Random(1)).pending[0], small())
    expected = two_workers.run(evaluate_task, task, "expected", "the expected evaluation")
    actors = two_workers.actors(Evaluations)
    assert same(actors.call("evaluate", task, lambda: None), expected)  # the actors are made
    first = min(actors._actors)  # an idle cluster's call goes to the first worker
    pid = two_workers.client.run(os.getpid, workers=[first])[first]
    os.kill(pid, signal.SIGKILL)
    until(lambda: not _alive(pid), f"worker {pid} to die")
    fallbacks = actors.fallbacks
    done = actors.call("evaluate", task, lambda: two_workers.run(evaluate_task, task, "k", "k"))
    assert actors.fallbacks == fallbacks + 1
    assert same(done, expected)
    assert first not in actors._actors  # dropped; the restarted worker gets a new one
    until(lambda: len(two_workers.client.nthreads()) == 2, "the restarted worker")
    time.sleep(REFRESH_SECONDS)
    assert same(actors.call("evaluate", task, lambda: None), expected)
    assert len(actors._actors) == 2


def same(done, expected):
    """The same evaluation, its timing and its worker's folder aside."""
    result, other = done.result, expected.result
    files = [f.replace(done.folder, "FOLDER") for f in done.files]
    return (result.fitness, result.objectives, result.failure) == (
        other.fitness,
        other.objectives,
        other.failure,
    ) and files == [f.replace(expected.folder, "FOLDER") for f in expected.files]


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True
