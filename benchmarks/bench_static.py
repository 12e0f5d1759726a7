"""One GP evaluation on the baseline's static targets (5 trials of 20 vehicles for 160 s,
compiled), of thesis-test5's best and of Appendix D: to set two checkouts side by side.

Run from this repository against any checkout (its own code imported, the programs read
from it), alternating the two a few times on a shared machine:

    PYTHONPATH=CHECKOUT .venv/bin/python benchmarks/bench_static.py CHECKOUT

Prints each program's median CPU time of 9 evaluations.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
sys.path.insert(0, str(ROOT))

from converter import convert_text  # noqa: E402
from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402

PROGRAMS = {
    "thesis-test5's best": ROOT / "tests" / "simulator" / "programs" / "test5.sexpr",
    "Appendix D": ROOT / "examples" / "appendix-d.sexpr",
}


def main() -> None:
    shown = []
    with tempfile.TemporaryDirectory() as folder:
        for k, (label, source) in enumerate(PROGRAMS.items()):
            path = Path(folder) / f"c{k}.py"
            path.write_text(convert_text(source.read_text()))
            controller, world, config = load_controller(path), load_map("baseline"), SimConfig()
            run_trials(controller, world, config, 0, 1)  # warm: compiled or loaded
            times = []
            for r in range(9):
                start = time.process_time()
                run_trials(controller, world, config, 5 * r, 5)
                times.append(time.process_time() - start)
            shown.append(f"{label} {statistics.median(times) * 1e3:.1f} ms")
    print(f"{ROOT}: " + ", ".join(shown))


if __name__ == "__main__":
    main()
