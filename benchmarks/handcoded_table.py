"""The hand-coded controller (SPEC §7) over 100 trials per map: the README's table.

Run: .venv/bin/python benchmarks/handcoded_table.py [--trials N]
Trials use seeds 0 … N − 1, 20 vehicles, each map's default time; once at the SPEC's
maximum speed 2.0 and once at 1.0, the speed of the thesis's comparisons. Prints a
Markdown table.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402


def row(map_name: str, max_speed: float, trials: int) -> str:
    world = load_map(map_name)
    start = time.perf_counter()
    results = run_trials(
        load_controller("handcoded"), world, SimConfig(max_speed=max_speed), 0, trials
    )
    seconds = time.perf_counter() - start
    pairs = 20 * len(world.targets)
    reached = statistics.mean(r.targets_reached for r in results)
    fitness = [r.fitness for r in results]
    cells = [
        map_name,
        f"{max_speed:g}",
        f"{reached:.1f} / {pairs} ({100 * reached / pairs:.0f} %)",
        f"{statistics.mean(r.crashes for r in results):.1f}",
        f"{statistics.mean(fitness):,.0f}",
        f"{statistics.median(fitness):,.0f}",
        f"{statistics.mean(r.target_dist for r in results):,.0f}",
        f"{statistics.mean(r.center_dist for r in results):,.0f}",
        f"{seconds:.1f} s",
    ]
    return "| " + " | ".join(cells) + " |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100)
    args = parser.parse_args()
    print("| map | max speed | targets reached (mean) | crashes (mean) | fitness mean |", end="")
    print(" fitness median | D mean | C mean | wall |")
    print("|---|---|---|---|---|---|---|---|---|")
    for max_speed in (2.0, 1.0):
        for map_name in ("baseline", "map2", "map3"):
            print(row(map_name, max_speed, args.trials), flush=True)


if __name__ == "__main__":
    main()
