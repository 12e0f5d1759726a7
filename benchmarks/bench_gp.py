"""A full GP run (default: the thesis-test5 preset) and where its time goes.

    .venv/bin/python benchmarks/bench_gp.py                       # thesis-test5, 2 workers
    .venv/bin/python benchmarks/bench_gp.py --evaluations 700 --pipeline process
    .venv/bin/python benchmarks/bench_gp.py --validation-trials 0  # the evolution alone

Prints the wall time, evaluations per second, and the share of the workers' time spent
outside simulation: 1 - (sum of the simulate calls' times) / (workers x wall time). That
share holds conversion, files, the engine's own work and idle workers; the simulate calls'
times hold, besides the flight itself, the server's request handling and the loading of the
controller module (simulate does not report its own time). The engine's and the servers'
CPU seconds are printed too. The run directory is kept (runs/bench-PRESET).
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run as a script

from benchmarks.yardstick import yardstick  # noqa: E402
from gp.params import build  # noqa: E402
from gp.run.runner import execute, new_run  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="thesis-test5")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--evaluations", type=int)
    parser.add_argument("--pipeline", choices=["serve", "process"], default="serve")
    parser.add_argument("--validation-trials", type=int, help="the best's (the preset's)")
    args = parser.parse_args()
    options = {"workers": args.workers, "pipeline": args.pipeline}
    options["validation_trials"] = args.validation_trials
    params = build(args.preset, options=options | {"evaluations": args.evaluations})
    out = Path("runs") / f"bench-{args.preset}-{args.pipeline}"
    run_dir, state = new_run(out, params, force=True)
    print(f"yardstick: {yardstick():.3f} s")
    start = time.perf_counter()
    summary = execute(run_dir, params, state, show_progress=True)
    wall = time.perf_counter() - start
    report(summary, wall, params.worker_count, out)


def report(summary: dict, wall: float, workers: int, out: Path) -> None:
    evaluations = summary["evaluations"]
    simulating = summary["simulation_seconds"]
    evaluating = summary["evaluation_seconds"]
    engine = resource.getrusage(resource.RUSAGE_SELF)
    servers = resource.getrusage(resource.RUSAGE_CHILDREN)
    figures = {
        "evaluations": evaluations,
        "workers": workers,
        "wall_seconds": round(wall, 1),
        "evaluations_per_second": round(evaluations / wall, 2),
        "simulate_call_seconds_per_evaluation": round(simulating / evaluations, 3),
        "outside_simulation_share_of_worker_time": round(1 - simulating / (workers * wall), 4),
        # an evaluation's time holds its wait for a simulate server (two are in flight per
        # worker): this share is the time each evaluation spends not in its simulate call
        "outside_simulate_share_of_evaluation_time": round(1 - simulating / evaluating, 4),
        "engine_cpu_seconds": round(engine.ru_utime + engine.ru_stime, 1),
        "server_cpu_seconds": round(servers.ru_utime + servers.ru_stime, 1),
        "best_fitness": summary["best_fitness"],
        "failures": summary["failures"],
    }
    for key, value in figures.items():
        print(f"{key:45s} {value}")
    print(f"yardstick: {yardstick():.3f} s")
    (out / "bench.json").write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
