"""Simulator figures: one GP evaluation with cone contact, and steps of large swarms.

Run: .venv/bin/python benchmarks/bench_simulator.py [--repeats R] [--skip-large]
A GP evaluation is 5 trials × 20 vehicles × 160 time units at dt 0.05 (3,200 steps), as
`simulate` flies it in a long-lived process (`--serve`): warm, the controller converted by
`convert` from examples/appendix-d.sexpr, its PROGRAM on the compiled register machine;
then the same evaluation through control(s), step by step (the yardstick of the compiled
path, measured in the same run). Prints medians of R runs (each on new seeds), the share
of control(s) in the step-by-step one, and a fixed machine yardstick before and after.
Large swarms: the hand-coded controller with unit urges at maximum speed 1.0, the start cube
sized so that each vehicle starts with about 20 others within its sensor radius (a
20-vehicle swarm's view: side (n / ρ)^⅓, ρ = 20 / (4/3 π 8³)), the first 10 time units
(200 steps): few crash, and the figure is per live vehicle.
"""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.yardstick import yardstick  # noqa: E402
from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402


def converted_appendix_d(workdir: Path) -> str:
    out = workdir / "appendix_d.py"
    convert = Path(sys.executable).parent / "convert"
    subprocess.run(
        [str(convert), str(ROOT / "examples" / "appendix-d.sexpr"), "-o", str(out)], check=True
    )
    return str(out)


def timed(controller, world, config, seed: int, trials: int) -> tuple[float, float, list]:
    """Wall and CPU seconds: on a shared machine the CPU time is what an idle one would take."""
    wall, cpu = time.perf_counter(), time.process_time()
    results = run_trials(controller, world, config, seed, trials)
    return time.perf_counter() - wall, time.process_time() - cpu, results


def evaluation(controller, world, repeats: int, label: str) -> list:
    timed(controller, world, SimConfig(), 0, 1)  # warm: compiled kernels loaded, caches filled
    runs = [timed(controller, world, SimConfig(), 5 * r, 5) for r in range(repeats)]
    wall, cpu = [w for w, _, _ in runs], [c for _, c, _ in runs]
    crashes = statistics.mean(sum(t.crashes for t in results) / 5 for _, _, results in runs)
    print(
        f"  {label}: wall median {statistics.median(wall):.3f} s (min {min(wall):.3f}, max "
        f"{max(wall):.3f}); CPU median {statistics.median(cpu):.3f} s; {repeats} runs; "
        f"{crashes:.1f} of 20 crash per trial"
    )
    return [results for _, _, results in runs]


def without_program(module_path: str, workdir: Path) -> str:
    """The same controller module without its PROGRAM: simulate calls control(s)."""
    text = Path(module_path).read_text()
    out = workdir / "appendix_d_control.py"
    out.write_text(text.replace("PROGRAM = (", "_PROGRAM = (", 1))
    return str(out)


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
    total, _, _ = timed(controller, world, SimConfig(), 0, 5)
    controller.module.control = inner
    print(f"  of one {total:.3f} s evaluation, control(s) itself took {spent[0]:.3f} s")


def large(controller, world, vehicles: int, repeats: int) -> None:
    side = (vehicles / (20 / (4 / 3 * math.pi * 8.0**3))) ** (1 / 3)
    config = SimConfig(vehicles=vehicles, start_side=side, time=10.0, max_speed=1.0)
    timed(controller, world, config.replace(time=0.1), 0, 1)  # warm
    runs = [timed(controller, world, config, r, 1) for r in range(repeats)]
    steps = round(config.time / config.dt)
    wall = statistics.median(w for w, _, _ in runs)
    alive = statistics.mean(vehicles - res[0].crashes for _, _, res in runs)
    per_step = wall / steps * 1e3
    print(
        f"  {vehicles:6} vehicles (start cube {side:5.1f}): {per_step:7.3f} ms a step, "
        f"{per_step / alive * 1e6:6.1f} ns per live vehicle; {alive:.0f} alive after 10 "
        f"time units (median of {repeats})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--skip-large", action="store_true")
    args = parser.parse_args()
    world = load_map("baseline")
    print(f"yardstick: {yardstick():.3f} s")
    with tempfile.TemporaryDirectory() as tmp:
        module = converted_appendix_d(Path(tmp))
        controller = load_controller(module)
        stepwise = load_controller(without_program(module, Path(tmp)))
    print("GP evaluation, Appendix D, 5 trials x 20 vehicles x 160 time units (3,200 steps):")
    compiled = evaluation(controller, world, args.repeats, "PROGRAM compiled  ")
    yardstick_runs = evaluation(stepwise, world, args.repeats, "control(s) per step")
    assert compiled == yardstick_runs, "the two paths must fly the same trials"
    controller_share(stepwise, world)
    if not args.skip_large:
        print("Large swarms, handcoded-unit, about 20 neighbours each, 10 time units:")
        unit = load_controller("handcoded-unit")
        for vehicles, repeats in ((100, 5), (1000, 3), (10_000, 1)):
            large(unit, world, vehicles, repeats)
    print(f"yardstick: {yardstick():.3f} s")


if __name__ == "__main__":
    main()
