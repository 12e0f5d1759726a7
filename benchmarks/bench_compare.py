"""The thesis's full comparison: 4 controllers × 5 configurations × 100 trials = 2,000 trials.

Run: .venv/bin/python benchmarks/bench_compare.py [CONTROLLER ...] [--workers W]
Controllers default to the two hand-coded ones and the two evolved controllers of the
example report (examples/thesis-comparison/); the report is written to runs/bench-compare/. Paths
are relative to the repository root, where gp compare runs.
Prints the wall time of the whole ``gp compare`` process (start-up, conversion, trials,
statistics, report and charts) and the trials per second.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # run as a script

from benchmarks.yardstick import yardstick  # noqa: E402
from primitives.workers import worker_count  # noqa: E402

EXAMPLE = "examples/thesis-comparison"  # paths relative to ROOT, where gp compare runs
DEFAULT = ["handcoded", "handcoded-unit", f"{EXAMPLE}/test5.sexpr", f"{EXAMPLE}/test6.sexpr"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("controllers", nargs="*", default=DEFAULT)
    parser.add_argument("--workers", type=int, default=worker_count())
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--out", type=Path, default=Path("runs/bench-compare"))
    args = parser.parse_args()
    gp = Path(sys.executable).parent / "gp"
    command = [str(gp), "compare", *args.controllers, "--configs", "thesis"]
    command += ["--trials", str(args.trials), "--workers", str(args.workers)]
    command += ["--out", str(args.out), "--force"]  # replaces the previous benchmark's
    print(f"yardstick: {yardstick():.3f} s")
    start = time.perf_counter()
    subprocess.run(command, check=True, cwd=ROOT)
    wall = time.perf_counter() - start
    trials = json.loads((ROOT / args.out / "timing.json").read_text())["trials"]
    print(f"gp compare: {len(args.controllers)} controllers × 5 configurations × {args.trials}")
    rate = trials / wall
    print(f"  {trials} trials, {args.workers} workers: {wall:.1f} s wall, {rate:.1f} trials/s")
    print(f"yardstick: {yardstick():.3f} s")


if __name__ == "__main__":
    main()
