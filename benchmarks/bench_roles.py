"""One GP evaluation (5 trials, baseline, 20 vehicles, 160 time units, the compiled
register machine) of a swarm of two roles against the one-tree evaluation, same run.

Run: .venv/bin/python benchmarks/bench_roles.py [--repeats R]
Three controllers, flown R times each on the same seeds, alternated so that the machine's
load falls on all alike: Appendix D alone; Appendix D as both trees of a two-role module
(roles 15/5: the very same flight, so the ratio is the machine's cost of roles alone);
and a two-role module of Appendix D (15 vehicles) and thesis-test5's best (5). Prints CPU
medians, the ratio to Appendix D alone, and the same per vehicle-step flown (a flight
ends when its last vehicle crashes), beside the yardstick.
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

APPENDIX_D = (ROOT / "examples" / "appendix-d.sexpr").read_text()
TEST5 = (ROOT / "tests" / "simulator" / "programs" / "test5.sexpr").read_text()


def two_trees(first: str, second: str) -> str:
    return f"Tree 0:\n{first.strip()}\nTree 1:\n{second.strip()}\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    world, one, roles = load_map("baseline"), SimConfig(), SimConfig(roles=(15, 5))
    with tempfile.TemporaryDirectory() as folder:
        sources = {
            "Appendix D, one tree": (APPENDIX_D, one),
            "Appendix D as both roles (15/5)": (two_trees(APPENDIX_D, APPENDIX_D), roles),
            "Appendix D (15) and test5's best (5)": (two_trees(APPENDIX_D, TEST5), roles),
        }
        flights = {}
        for k, (label, (text, config)) in enumerate(sources.items()):
            path = Path(folder) / f"c{k}.py"
            path.write_text(convert_text(text))
            flights[label] = (load_controller(path), world, config)
        sticks = [yardstick(3)]
        cpu, flown = alternated(flights, args.repeats)
        sticks.append(yardstick(3))
    print(f"one evaluation (5 trials), median CPU of {args.repeats}:")
    print_ratios(cpu, flown, args.repeats, "one tree")
    print(f"yardstick {statistics.median(sticks) * 1e3:.2f} ms (median of {len(sticks)})")


if __name__ == "__main__":
    main()
