"""One GP evaluation (5 trials, baseline, 20 vehicles, 160 time units, the compiled
register machine) under ``dynamics = "point-mass"`` against the kinematic one, same run.

Run: .venv/bin/python benchmarks/bench_physics.py [--repeats R]
For Appendix D (converted by `convert`) and thesis-test5's best (examples/thesis-comparison),
each world is flown R times on the same seeds, the worlds alternated so that the machine's
load falls on all alike; prints CPU medians, the ratio to kinematic, and the vehicle-steps
flown (a flight ends when its last vehicle crashes, so a world where vehicles crash later
flies more steps: the cost a vehicle-step is the fair ratio), beside the yardstick.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.bench_simulator import converted_appendix_d  # noqa: E402
from benchmarks.yardstick import yardstick  # noqa: E402
from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402

WORLDS = {
    "kinematic": SimConfig(),
    "point-mass": SimConfig(dynamics="point-mass"),
    "point-mass, wind 1 m/s and gusts σ 0.5": SimConfig(
        dynamics="point-mass", wind_x=1.0, gust_sigma=0.5
    ),
}


def vehicle_steps(results: list, config: SimConfig) -> float:
    """Vehicle-steps flown: each vehicle until it crashed, or all 3,200 steps."""
    steps = round(160.0 / config.dt)
    total = 0.0
    for trial in results:
        lost = trial.crashes
        crashed_steps = (trial.mean_crash_time or 0.0) / config.dt * lost
        total += (20 - lost) * steps + crashed_steps
    return total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    world = load_map("baseline")
    with tempfile.TemporaryDirectory() as folder:
        controllers = {
            "Appendix D": load_controller(converted_appendix_d(Path(folder))),
            "thesis-test5's best": load_controller(
                ROOT / "examples" / "thesis-comparison" / "controllers" / "test5.py"
            ),
        }
        sticks = [yardstick(3)]
        for name, controller in controllers.items():
            cpu: dict[str, list[float]] = {w: [] for w in WORLDS}
            flown: dict[str, float] = {}
            for config in WORLDS.values():  # warm: every kernel compiled or loaded
                run_trials(controller, world, config, 0, 1)
            for r in range(args.repeats):
                for label, config in WORLDS.items():
                    start = time.process_time()
                    results = run_trials(controller, world, config, 5 * r, 5)
                    cpu[label].append(time.process_time() - start)
                    flown[label] = flown.get(label, 0.0) + vehicle_steps(results, config)
            sticks.append(yardstick(3))
            print(f"{name} (5 trials, median CPU of {args.repeats}):")
            base = statistics.median(cpu["kinematic"])
            base_rate = base / flown["kinematic"]
            for label, times in cpu.items():
                median = statistics.median(times)
                rate = median / flown[label]
                per_trial = flown[label] / args.repeats / 5
                print(f"  {label}: {median * 1e3:.1f} ms, {median / base:.2f}× kinematic; "
                      f"{rate / base_rate:.2f}× a vehicle-step "
                      f"({per_trial:,.0f} vehicle-steps a trial)")  # fmt: skip
    print(f"yardstick {statistics.median(sticks) * 1e3:.2f} ms (median of {len(sticks)})")


if __name__ == "__main__":
    main()
