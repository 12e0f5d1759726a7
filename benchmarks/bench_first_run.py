"""What a newcomer waits for: the kernels' one-time compile, and the README's main jobs warm.

    .venv/bin/python benchmarks/bench_first_run.py              # compile, quick, search-quick
    .venv/bin/python benchmarks/bench_first_run.py --repeats 3  # medians of 3 warm runs each

Times the real command lines, as `make run` starts them: ``gp evolve`` on an empty
``NUMBA_CACHE_DIR`` (the compile gp does before its first evaluation, as it reports it, and
the whole run), then ``gp evolve --preset quick`` and ``--preset search-quick`` on the warm
cache. The yardstick is timed before and after; the load average is printed beside it.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run as a script

from benchmarks.yardstick import yardstick  # noqa: E402

GP = Path(sys.executable).parent / "gp"
COMPILED = re.compile(r"kernels compiled in (\d+) s")


def evolve(preset: str, out: Path, env: dict[str, str] | None = None) -> tuple[float, str]:
    """Seconds of ``gp evolve --preset PRESET`` (its compile, if any, included); its stderr."""
    start = time.monotonic()
    done = subprocess.run(
        [str(GP), "evolve", "--preset", preset, "--out", str(out), "--force"],
        capture_output=True, text=True, env=env,
    )  # fmt: skip
    if done.returncode != 0:
        raise SystemExit(f"gp evolve --preset {preset} failed:\n{done.stderr}")
    return time.monotonic() - start, done.stderr


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="warm runs of each preset")
    parser.add_argument("--no-compile", action="store_true", help="skip the cold-cache run")
    args = parser.parse_args()
    print(f"yardstick {yardstick():.4f} s, load {os.getloadavg()[0]:.1f}")
    with tempfile.TemporaryDirectory() as folder:
        if not args.no_compile:
            cold = {**os.environ, "NUMBA_CACHE_DIR": str(Path(folder) / "numba")}
            seconds, stderr = evolve("quick", Path(folder) / "cold", cold)
            compiled = COMPILED.search(stderr)
            said = f"{compiled.group(1)} s" if compiled else "not reported"
            print(f"cold cache: gp evolve --preset quick {seconds:.1f} s, its compile {said}")
        for preset in ("quick", "search-quick"):
            times = [evolve(preset, Path(folder) / preset)[0] for _ in range(args.repeats)]
            spread = ", ".join(f"{t:.1f}" for t in times)
            print(f"warm: gp evolve --preset {preset} median {statistics.median(times):.1f} s "
                  f"({spread})")  # fmt: skip
    print(f"yardstick {yardstick():.4f} s, load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
