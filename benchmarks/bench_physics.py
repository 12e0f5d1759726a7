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
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.alternated import alternated, print_ratios  # noqa: E402
from benchmarks.bench_simulator import converted_appendix_d  # noqa: E402
from benchmarks.yardstick import yardstick  # noqa: E402
from simulator import SimConfig, load_controller, load_map  # noqa: E402

WORLDS = {
    "kinematic": SimConfig(),
    "point-mass": SimConfig(dynamics="point-mass"),
    "point-mass, wind 1 m/s and gusts σ 0.5": SimConfig(
        dynamics="point-mass", wind_x=1.0, gust_sigma=0.5
    ),
}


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
            flights = {label: (controller, world, config) for label, config in WORLDS.items()}
            cpu, flown = alternated(flights, args.repeats)
            sticks.append(yardstick(3))
            print(f"{name} (5 trials, median CPU of {args.repeats}):")
            print_ratios(cpu, flown, args.repeats, "kinematic")
    print(f"yardstick {statistics.median(sticks) * 1e3:.2f} ms (median of {len(sticks)})")


if __name__ == "__main__":
    main()
