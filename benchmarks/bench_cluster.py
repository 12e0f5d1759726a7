"""The cluster path against the local pool: a whole GP run each way, and what one evaluation
costs more on a cluster.

    .venv/bin/python benchmarks/bench_cluster.py                 # thesis-test5, 3 runs each way
    .venv/bin/python benchmarks/bench_cluster.py --repeats 1 --evaluations 700

1. Full runs (default ``thesis-test5``, 2,100 evaluations): the local pool with 2 workers
   and ``--cluster local:2`` (a LocalCluster of 2 worker processes, 1 thread each) with 4
   evaluations in flight (its default) and with 2, alternated, ``--repeats`` times each;
   medians of the wall times, and a check that every run gives the same evolution.csv
   (timing aside) and best as the local pool's. The best is not validated (that is
   local, the same either way).
2. Per evaluation, one at a time on a quiet cluster (``--single`` evaluations of the
   preset's initial population): the round trip of the cluster path, the worker's own
   evaluation inside it (Figure 11 in its folder), the GP side's writing of the three files,
   and the same evaluations through the local servers. Medians, in ms.
"""

from __future__ import annotations

import argparse
import random
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run as a script

from benchmarks.yardstick import yardstick  # noqa: E402
from gp.cluster.client import open_cluster, with_cluster_workers  # noqa: E402
from gp.cluster.worker import Evaluated  # noqa: E402
from gp.engine.steady_state import start  # noqa: E402
from gp.evaluation.individual import FileEvaluator  # noqa: E402
from gp.params import Params, build  # noqa: E402
from gp.run.runner import execute, new_run  # noqa: E402
from tests.gp.run.test_resume import best_of, rows_without_timing  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="thesis-test5")
    parser.add_argument("--evaluations", type=int)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--single", type=int, default=100)
    args = parser.parse_args()
    params = build(args.preset, options={"workers": 2, "evaluations": args.evaluations})
    print(f"yardstick: {yardstick():.3f} s")
    full_runs(params, args.preset, args.repeats)
    per_evaluation(params, args.single)
    print(f"yardstick: {yardstick():.3f} s")


WAYS = {  # name: (on the cluster, evaluations in flight; 0: the default)
    "local pool, 2 workers": (False, 2),
    "--cluster local:2 (4 in flight, the default)": (True, 0),
    "--cluster local:2 --workers 2": (True, 2),
}


def full_runs(params: Params, preset: str, repeats: int) -> None:
    walls: dict[str, list[float]] = {way: [] for way in WAYS}
    cpus: dict[str, list[float]] = {way: [] for way in WAYS}
    runs: dict[str, Path] = {}
    for repeat in range(repeats):
        for number, (way, (on_cluster, workers)) in enumerate(WAYS.items()):
            out = Path("runs") / f"bench-cluster-{preset}-{number}"
            wall, cpu = _one_run(params.replace(workers=workers), out, on_cluster)
            walls[way].append(wall)
            cpus[way].append(cpu)
            runs[way] = out
            print(f"run {repeat + 1}  {way:45s} {wall:7.1f} s  CPU {cpu:6.1f} s", flush=True)
    first = next(iter(WAYS))
    local, local_cpu = statistics.median(walls[first]), statistics.median(cpus[first])
    for way, times in walls.items():
        same = rows_without_timing(runs[way]) == rows_without_timing(runs[first])
        same = same and best_of(runs[way]) == best_of(runs[first])
        median, cpu = statistics.median(times), statistics.median(cpus[way])
        more = (cpu - local_cpu) / params.evaluations * 1e3
        print(
            f"full run, {way:45s} median {median:6.1f} s  x{median / local:.3f}  "
            f"CPU {cpu:6.1f} s (+{more:.1f} ms an evaluation)  same: {same}"
        )


def _one_run(params: Params, out: Path, on_cluster: bool) -> tuple[float, float]:
    """Wall seconds of the run, and the CPU seconds of this process and all it started
    (the cluster's scheduler, workers and their servers; the local pool's servers)."""
    before = _cpu()
    with open_cluster("local:2" if on_cluster else None, show=False) as cluster:
        params = with_cluster_workers(params, cluster)
        run_dir, state = new_run(out, params, force=True)
        begin = time.perf_counter()
        execute(run_dir, params, state, show_progress=False, validate=False, cluster=cluster)
        wall = time.perf_counter() - begin
        if cluster is not None:
            from gp.cluster.worker import Evaluations

            fallbacks = cluster.actors(Evaluations).fallbacks
            print(f"  (evaluations through the scheduler, not an actor: {fallbacks})")
    return wall, _cpu() - before


def _cpu() -> float:
    usages = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    return sum(usage.ru_utime + usage.ru_stime for usage in usages)


def per_evaluation(params: Params, count: int) -> None:
    jobs = start(params, random.Random(params.seed)).pending[:count]
    with tempfile.TemporaryDirectory(dir="runs") as folder:
        local = FileEvaluator(Path(folder), params)
        local.evaluate(jobs[0])  # servers started and warm
        local_ms = [_ms(lambda job=job: local.evaluate(job)) for job in jobs]
        local.close()
        print(f"one evaluation at a time, {len(jobs)} evaluations, medians:")
        print(f"  {'local evaluation (FileEvaluator)':50s} {statistics.median(local_ms):7.1f} ms")
        for through_scheduler in (False, True):
            timed = _cluster_evaluations(params, Path(folder), jobs, through_scheduler)
            _print_cluster(*timed, "task through the scheduler" if through_scheduler else "actor")


def _print_cluster(trip: list[float], worker: list[float], files: list[float], way: str) -> None:
    whole = [t + f for t, f in zip(trip, files, strict=True)]
    figures = {
        f"cluster, {way}: call to files written": whole,
        "  the worker's evaluation (Figure 11 in its folder)": worker,
        "  the call: sending, transfer, answer": [t - w for t, w in zip(trip, worker, strict=True)],
        "  writing the three files here (atomically)": files,
        "  overhead: all but the worker's evaluation": [
            a - w for a, w in zip(whole, worker, strict=True)
        ],
    }
    for name, values in figures.items():
        print(f"  {name:50s} {statistics.median(values):7.1f} ms")


def _cluster_evaluations(
    params: Params, folder: Path, jobs: list, through_scheduler: bool
) -> tuple[list[float], list[float], list[float]]:
    """(round trip to the result, the worker's evaluation, writing the files) per job, ms:
    each a call of the workers' actors (as a run makes them) or a task through the
    scheduler (as a failed call is made again)."""
    from gp.cluster.evaluator import ClusterEvaluator
    from gp.cluster.worker import EvaluationTask, evaluate_task

    trip, worker, files = [], [], []
    with open_cluster("local:2", show=False) as cluster:
        assert cluster is not None
        evaluator = ClusterEvaluator(cluster, folder, params)
        evaluator.evaluate(jobs[0])  # the workers' servers started and warm
        for job in jobs:
            task = EvaluationTask(job, params)
            begin = time.perf_counter()
            if through_scheduler:
                done = cluster.run(evaluate_task, task, "bench", "bench")
            else:
                done = evaluator.actors.call("evaluate", task, _no_fallback)
            middle = time.perf_counter()
            evaluator.keep(job, done)
            trip.append((middle - begin) * 1e3)
            files.append((time.perf_counter() - middle) * 1e3)
            worker.append(done.result.seconds * 1e3)
    return trip, worker, files


def _no_fallback() -> Evaluated:
    raise RuntimeError("an actor's call failed: the figures would not be the actor's")


def _ms(action: object) -> float:
    begin = time.perf_counter()
    action()  # type: ignore[operator]
    return (time.perf_counter() - begin) * 1e3


if __name__ == "__main__":
    main()
