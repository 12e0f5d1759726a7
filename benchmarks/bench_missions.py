"""One GP evaluation (5 trials, 20 vehicles, 160 time units, the compiled register machine)
of each shipped mission against the same evaluation on the baseline's static targets.

Run: .venv/bin/python benchmarks/bench_missions.py [--repeats R]
thesis-test5's best flies every map (on recon-square with getNearestUnseen for its
getTargetPosition), R times each on the same seeds, the maps alternated so that the
machine's load falls on all alike. Prints CPU medians, the ratio to the baseline, and the
same per vehicle-step flown (a flight ends when its last vehicle crashes), beside the
yardstick. The target is at most 1.3× the baseline's evaluation (issue 21).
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
from benchmarks.yardstick import yardstick  # noqa: E402
from converter import convert_text  # noqa: E402
from simulator import SimConfig, load_controller, load_map  # noqa: E402

TEST5 = (ROOT / "tests" / "simulator" / "programs" / "test5.sexpr").read_text()
MAPS = ("baseline", "tracking-circle", "tracking-figure8", "shifting-goals", "recon-square")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    config = SimConfig()
    with tempfile.TemporaryDirectory() as folder:
        flights = {}
        for name in MAPS:
            text = (
                TEST5.replace("getTargetPosition", "getNearestUnseen") if "recon" in name else TEST5
            )
            path = Path(folder) / f"{name.replace('-', '_')}.py"
            path.write_text(convert_text(text))
            flights[name] = (load_controller(path), load_map(name), config)
        sticks = [yardstick(3)]
        cpu, flown = alternated(flights, args.repeats)
        sticks.append(yardstick(3))
    print(f"one evaluation (5 trials) of thesis-test5's best, median CPU of {args.repeats}:")
    print_ratios(cpu, flown, args.repeats, "the baseline")
    print(f"yardstick {statistics.median(sticks) * 1e3:.2f} ms (median of {len(sticks)})")


if __name__ == "__main__":
    main()
