"""What issue 33's options cost the engine: a thesis-size run (350 × 2,100) of the loop
with an in-process evaluator that returns at once, so that only the engine's own work is
timed (program names, the archive, the memory's spread, clone retries, the deselection),
per evaluation; beside it, with ``--run DIR``, a finished real run's wall time per
evaluation (the engine works in the main thread while the workers fly, so this is an upper
bound of what the engine adds to a run).

    .venv/bin/python benchmarks/bench_search.py             # medians of 3 runs per option
    .venv/bin/python benchmarks/bench_search.py --repeats 5 --run runs/thesis-test5-4357

With ``--run DIR``, the champion's cost too: the run's candidates (champions.csv) flown
again on 20 and on 50 trials each, one process at a time, against the run's wall time
(per worker); summary.json's end_seconds["champion"] is the same figure as the run spent it.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run as a script

from benchmarks.yardstick import yardstick  # noqa: E402
from gp.engine.jobs import FunctionEvaluator  # noqa: E402
from gp.engine.steady_state import run, start  # noqa: E402
from gp.engine.tree import trees_depth, trees_size  # noqa: E402
from gp.params import Params, build  # noqa: E402

OPTIONS = {
    "thesis-test5 (copies kept)": {},
    "copies flown (before issue 33)": {"copy_fitness": False},
    "program memory": {"program_memory": True},
    "clone retries 100": {"clone_retries": 100},
    "tournament-worst": {"replacement": "tournament-worst"},
    "search preset": "search",
}


def noisy(trees, seed):
    """A fitness with the landscape of a size target and the noise of a flight."""
    return abs(trees_size(trees) - 21) + trees_depth(trees) / 10 + random.Random(seed).random()


def engine_seconds(params: Params) -> float:
    rng = random.Random(params.seed)
    state = start(params, rng)
    began = time.perf_counter()
    run(params, FunctionEvaluator(noisy), rng, state)
    return time.perf_counter() - began


def wall_per_evaluation(run: Path) -> float:
    """A finished run's wall seconds per evaluation (its summary.json)."""
    summary = json.loads((run / "summary.json").read_text())
    return summary["wall_seconds"] / summary["evaluations"]


def champion_seconds(run: Path, trials: int) -> float:
    """Wall seconds to fly the run's champion candidates (champions.csv) on ``trials``
    trials each on one warm simulate server, as a one-worker run's end does."""
    import csv

    from gp.evaluation.pool import ServerPool

    with open(run / "champions.csv", newline="") as handle:
        evaluations = [int(row["evaluation"]) for row in csv.DictReader(handle)]
    with ServerPool("simulate", workers=1, timeout=600) as pool:
        warm = ["--describe", "--map", "baseline"]
        pool.run(warm, 600)  # the server's start is not the champion's
        began = time.perf_counter()
        for evaluation in evaluations:
            module = run / "individuals" / f"ind-{evaluation:06d}.py"
            args = [str(module), "--map", "baseline", "--trials", str(trials), "--seed", "12345"]
            answer = pool.run([*args, "--json"], 600)
            if not answer.ok:
                raise SystemExit(f"{module}: {answer.stderr}")
        return time.perf_counter() - began


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--run", type=Path, help="a finished thesis-size run directory")
    args = parser.parse_args()
    print(f"yardstick: {yardstick():.4f} s")
    real = wall_per_evaluation(args.run) if args.run else None
    if real is not None:
        print(f"{args.run}: {real * 1000:.1f} ms of wall time per evaluation")
        summary = json.loads((args.run / "summary.json").read_text())
        workers, wall = summary["workers"], summary["wall_seconds"]
        for trials in (20, 50):
            seconds = champion_seconds(args.run, trials) / workers
            print(
                f"the champion on {trials} trials: {seconds:.1f} s = {seconds / wall:.1%} of "
                f"the run's {wall:.0f} s ({workers} workers)"
            )
    base = build("thesis-test5", options={"workers": 1, "breed_ahead": 1})
    for name, changes in OPTIONS.items():
        params = build(changes, options={"workers": 1, "breed_ahead": 1}) if isinstance(
            changes, str) else base.replace(**changes)  # fmt: skip
        seconds = statistics.median(engine_seconds(params) for _ in range(args.repeats))
        per = seconds / params.evaluations
        share = f" = {per / real:6.2%} of the run's" if real else ""
        print(f"{name:32s} engine {per * 1000:6.3f} ms/evaluation{share}")
    print(f"yardstick: {yardstick():.4f} s")


if __name__ == "__main__":
    main()
