"""How long each program takes to start: its --help, a whole process, as a user (or a test
that runs the program) waits for it.

Run: .venv/bin/python benchmarks/bench_startup.py [--repeats R] [--ref REV]
Prints the median wall seconds of R runs of each command line, and the yardstick before and
after. With --ref, the same command lines of another revision (a git worktree made in a
temporary folder, run with this .venv's Python and that tree first on PYTHONPATH) are
timed alternately with this tree's, so that both see the same machine.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.yardstick import yardstick  # noqa: E402

COMMANDS = (
    ("gp", "--help"),
    ("gp", "evolve", "--help"),
    ("gp", "multirun", "--help"),
    ("gp", "compare", "--help"),
    ("simulate", "--help"),
    ("convert", "--help"),
)


def started(command: tuple[str, ...], tree: Path) -> float:
    program = str(Path(sys.executable).parent / command[0])
    env = {**os.environ, "PYTHONPATH": str(tree)}
    start = time.perf_counter()
    subprocess.run([program, *command[1:]], env=env, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--ref", help="a git revision to time alternately with this tree")
    args = parser.parse_args()
    print(f"yardstick before: {yardstick():.4f} s")
    with tempfile.TemporaryDirectory() as scratch:
        trees = {"this tree": ROOT}
        if args.ref:
            other = Path(scratch) / "ref"
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(other),
                            args.ref], check=True, capture_output=True)  # fmt: skip
            trees[args.ref] = other
        try:
            for command in COMMANDS:
                times: dict[str, list[float]] = {name: [] for name in trees}
                for _ in range(args.repeats):  # alternated: both see the same minutes
                    for name, tree in trees.items():
                        times[name].append(started(command, tree))
                figures = ", ".join(f"{n} {statistics.median(t):.2f} s" for n, t in times.items())
                print(f"  {' '.join(command)}: {figures} (medians of {args.repeats})")
        finally:
            if args.ref:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                                str(trees[args.ref])], check=False)  # fmt: skip
    print(f"yardstick after: {yardstick():.4f} s")


if __name__ == "__main__":
    main()
