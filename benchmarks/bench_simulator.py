"""Simulator figures: one GP evaluation on Appendix D, and one trial of 100 and 1,000 vehicles.

Run: .venv/bin/python benchmarks/bench_simulator.py [--repeats R] [--skip-large]
A GP evaluation is 5 trials × 20 vehicles × 160 time units at dt 0.05 (3,200 steps), as
`simulate` flies it in a long-lived process (`--serve`): warm, the controller converted by
`convert` from examples/appendix-d.sexpr. Prints the median of R runs (each on new seeds),
the same with the numpy engine, and where the time of one evaluation goes.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402


def converted_appendix_d(workdir: Path) -> str:
    out = workdir / "appendix_d.py"
    convert = Path(sys.executable).parent / "convert"
    subprocess.run(
        [str(convert), str(ROOT / "examples" / "appendix-d.sexpr"), "-o", str(out)], check=True
    )
    return str(out)


def timed(controller, world, config, seed: int, trials: int) -> tuple[float, list]:
    return timed_cpu(controller, world, config, seed, trials)[::2]


def timed_cpu(controller, world, config, seed: int, trials: int) -> tuple[float, float, list]:
    """Wall and CPU seconds: on a shared machine the CPU time is what an idle one would take."""
    wall, cpu = time.perf_counter(), time.process_time()
    results = run_trials(controller, world, config, seed, trials)
    return time.perf_counter() - wall, time.process_time() - cpu, results


def evaluation(controller, world, repeats: int, config: SimConfig) -> None:
    timed(controller, world, config, 0, 1)  # warm: compiled kernels loaded, caches filled
    runs = [timed_cpu(controller, world, config, 5 * r, 5) for r in range(repeats)]
    wall, cpu = [w for w, _, _ in runs], [c for _, c, _ in runs]
    print(
        f"  engine {config.engine:5}: wall median {statistics.median(wall):.3f} s "
        f"(min {min(wall):.3f}, max {max(wall):.3f}); CPU median {statistics.median(cpu):.3f} s"
        f" (min {min(cpu):.3f}); {repeats} runs"
    )


def controller_share(controller, world) -> None:
    """Time spent inside control(s) during one evaluation."""
    spent = [0.0]
    inner = controller.module.control

    def control(s):
        start = time.perf_counter()
        out = inner(s)
        spent[0] += time.perf_counter() - start
        return out

    controller.module.control = control
    total, _ = timed(controller, world, SimConfig(), 0, 5)
    controller.module.control = inner
    print(f"  of one {total:.3f} s evaluation, control(s) itself took {spent[0]:.3f} s")


def large(controller, world, vehicles: int, end: float, search: str = "auto") -> None:
    # the start cube grows to keep the 20-vehicle density (1,000 cones do not fit in 6³)
    side = 6.0 * (vehicles / 20) ** (1 / 3)
    config = SimConfig(vehicles=vehicles, start_side=side, time=end, neighbour_search=search)
    seconds, (result,) = timed(controller, world, config, 0, 1)
    steps = round(end / config.dt)
    tree = search == "kdtree" or (search == "auto" and vehicles >= config.kdtree_from)
    how = "k-d tree, numpy" if tree else "dense, numba"
    print(
        f"  {vehicles:5} vehicles, {end:g} time units ({how}, start cube {side:.1f}): "
        f"{seconds:.2f} s, {seconds / steps * 1e3:.2f} ms/step, {result.crashes} crashed"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--skip-large", action="store_true")
    args = parser.parse_args()
    world = load_map("baseline")
    with tempfile.TemporaryDirectory() as tmp:
        controller = load_controller(converted_appendix_d(Path(tmp)))
    print("GP evaluation, Appendix D, 5 trials x 20 vehicles x 160 time units (3,200 steps):")
    evaluation(controller, world, args.repeats, SimConfig())
    evaluation(controller, world, max(1, args.repeats // 3), SimConfig(engine="numpy"))
    controller_share(controller, world)
    if not args.skip_large:
        print("One trial, Appendix D (most crash within the first time units):")
        for vehicles in (100, 1000):
            large(controller, world, vehicles, 160.0)
        print("One trial, hand-coded controller, the first 10 time units:")
        handcoded = load_controller("handcoded")
        for vehicles in (20, 100, 1000):
            large(handcoded, world, vehicles, 10.0)
        large(handcoded, world, 100, 10.0, search="kdtree")


if __name__ == "__main__":
    main()
