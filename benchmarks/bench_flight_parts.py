"""Where a compiled GP evaluation's flight time goes, part by part of each step.

Run: .venv/bin/python benchmarks/bench_flight_parts.py [--run DIR] [--every K]
An instrumented copy of kernels.fly_program (and of fly_step's body) reads the CPU's cycle
counter (llvm.readcyclecounter) around each part of every step, over the 5-trial flights of
Appendix D (converted by `convert`) and of every K-th evolved individual of the second half
of a run directory (default runs/bench-thesis-test5-serve, if it is there: `bench_gp.py`
writes it), each on its own recorded seed. The copy calls the same kernels in the same
order; before it counts anything, each flight is flown by kernels.fly_program too and the
two must agree bit for bit (state and tally), so the shares are the real flight's. Prints
cycles a step and the share of each part, and the counter's rate against the wall clock.
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from llvmlite import ir  # noqa: E402
from numba import njit, types  # noqa: E402
from numba.core.extending import intrinsic  # noqa: E402

from benchmarks.bench_simulator import converted_appendix_d  # noqa: E402
from benchmarks.yardstick import yardstick  # noqa: E402
from simulator import SimConfig, kernels, load_controller, load_map  # noqa: E402
from simulator.fitness import new_tally  # noqa: E402
from simulator.inputs import build_inputs, with_noise_keys  # noqa: E402
from simulator.kernels.collide import pair_contacts, static_contacts  # noqa: E402
from simulator.kernels.dynamics import constrain_all  # noqa: E402
from simulator.kernels.mission import mission_step  # noqa: E402
from simulator.kernels.pairs import find_pairs  # noqa: E402
from simulator.kernels.program import layout, machine_values, run_program  # noqa: E402
from simulator.kernels.sense import SENSE_ROWS, sense_all  # noqa: E402
from simulator.kernels.step import _retire, _settle, _within  # noqa: E402
from simulator.program import program_of  # noqa: E402
from simulator.senses import Senses  # noqa: E402
from simulator.swarm import start_state  # noqa: E402
from simulator.trial import flight_steps  # noqa: E402

PARTS = (
    "pair list",
    "senses",
    "pairs that can touch",
    "register machine",
    "constraint",
    "move",
    "contact with solids",
    "contact between cones",
    "crashes settled",
    "targets and tally",
)
_SENSES = len(SENSE_ROWS)


@intrinsic
def _cycles(typingctx):
    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.IntType(64), [])
        fn = builder.module.globals.get("llvm.readcyclecounter")
        if fn is None:
            fn = ir.Function(builder.module, fnty, "llvm.readcyclecounter")
        return builder.call(fn, [])

    return types.int64(), codegen


@njit
def _fly_counted(state, inputs, wants, program, steps, static_dist, tally, counts):
    """kernels.fly_program with the counter read between its parts (no grid, no noise);
    counts[part] gathers cycles, counts[-1] the steps."""
    ops, dest, operands, line_role, results, registers, constants = program
    result = results[0]  # one role
    masks = np.zeros((1, state.alive.size), np.bool_)
    senses, velocity, position, _ = layout(registers)
    values = machine_values(registers, constants, state.alive.size)
    rows = state.alive.size
    table = values[senses : senses + _SENSES]
    pos, vel, alive = state.pos.reshape(-1, 3), state.vel.reshape(-1, 3), state.alive.reshape(-1)
    motion, body = inputs.motion, inputs.body
    marks = np.zeros(len(PARTS) + 1, np.int64)
    for step in range(steps):
        if not state.alive.any():
            return
        marks[0] = _cycles()
        for row in range(_SENSES):
            if wants[row]:
                table[row] = 0.0
        first, second = find_pairs(state.pos, state.alive, inputs.pair_radius, False)
        marks[1] = _cycles()
        if wants.any():
            scoring, sensing, solids = inputs.scoring, inputs.sensing, inputs.solids
            sense_all(state, scoring, sensing, solids, wants, first, second, table)
        marks[2] = _cycles()
        near_first, near_second = _within(pos, first, second, inputs.touch_radius)
        marks[3] = _cycles()
        values[velocity] = vel
        values[position] = pos
        masks[0] = alive
        run_program(ops, dest, operands, line_role, values, masks)
        marks[4] = _cycles()
        now_time = (step + 1) * motion.dt
        new_vel = vel.copy()
        constrain_all(vel, values[result], motion, new_vel, alive)
        marks[5] = _cycles()
        cause = np.zeros(alive.shape[0], np.int64)
        testing = alive.copy()
        last, now = pos.copy(), np.empty_like(pos)
        t0 = _cycles()  # the substeps' parts (5 to 8) are counted as they go
        for s in range(1, body.substeps + 1):
            along = motion.dt * (s / body.substeps)
            for m in range(pos.shape[0]):
                for c in range(3):
                    now[m, c] = pos[m, c] + new_vel[m, c] * along
            t1 = _cycles()
            static_contacts(last, now, new_vel, testing, body, inputs.solids, static_dist, cause)
            t2 = _cycles()
            pair_contacts(
                now, new_vel, testing, body, body.both_crash, near_first, near_second, cause
            )
            t3 = _cycles()
            _retire(testing, cause, last, now, now_time - motion.dt + along, tally, rows)
            t4 = _cycles()
            counts[5] += t1 - t0
            counts[6] += t2 - t1
            counts[7] += t3 - t2
            counts[8] += t4 - t3
            t0 = t4
        effort = np.empty(0)  # kinematic: the fuel is ‖v − v0‖
        n = state.alive.shape[1]
        crashed = _settle(pos, vel, alive, last, new_vel, cause, effort, tally.fuel, n)
        marks[9] = _cycles()
        counts[8] += marks[9] - t0
        tick = round(now_time / motion.dt)
        mission_step(state, inputs.scoring, tally, tick, now_time, crashed)
        marks[10] = _cycles()
        for part in (0, 1, 2, 3, 4, 9):
            counts[part] += marks[part + 1] - marks[part]
        counts[-1] += 1


def flights(run: Path | None, every: int, workdir: Path) -> list[tuple[str, object, int]]:
    """(label, controller, seed): Appendix D, then every K-th of the run's second half."""
    chosen = [("Appendix D", load_controller(converted_appendix_d(workdir)), 4357)]
    if run is not None and (run / "individuals").is_dir():
        modules = sorted((run / "individuals").glob("ind-*.py"))
        for path in modules[len(modules) // 2 :: every]:
            seed = json.loads(path.with_suffix(".json").read_text())["trials"][0]["seed"]
            chosen.append((path.stem, load_controller(str(path)), seed))
    return chosen


def count(chosen: list, config: SimConfig) -> np.ndarray:
    world = load_map("baseline")
    counts = np.zeros(len(PARTS) + 1, np.int64)
    for label, controller, seed in chosen:
        rngs = [np.random.default_rng(seed + k) for k in range(5)]
        inputs = build_inputs(config, world)
        state = start_state(rngs, inputs, config)
        inputs = with_noise_keys(inputs, rngs)
        program = program_of(controller.module, controller.name)
        wants = Senses(controller.terminals, state.alive.size).wants
        steps = flight_steps(config, world)[1]
        flown = []
        for fly in (kernels.fly_program, None):
            st, tally = copy.deepcopy(state), new_tally(state.alive.shape, inputs.scoring)
            static = kernels.static_distances(st.pos.reshape(-1, 3), inputs.solids)
            if fly is None:
                _fly_counted(st, inputs, wants, program, steps, static, tally, counts)
            else:
                roles = np.zeros(st.alive.size, np.int64)
                fly(st, inputs, False, wants, program, roles, steps, static, tally)
            flown.append([*st, *tally])
        for ours, real in zip(*flown, strict=True):
            if not np.array_equal(ours, real, equal_nan=True):
                raise SystemExit(f"{label}: the instrumented flight differs from fly_program")
    return counts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", type=Path, default=ROOT / "runs" / "bench-thesis-test5-serve")
    parser.add_argument("--every", type=int, default=30)
    args = parser.parse_args()
    config = SimConfig()
    if config.uses_grid or config.sensor_noise or config.actuator_noise:
        raise SystemExit("the instrumented flight covers the default: no grid, no noise")
    print(f"yardstick: {yardstick():.3f} s")
    with tempfile.TemporaryDirectory() as tmp:
        chosen = flights(args.run, args.every, Path(tmp))
        for group, label in ((chosen[:1], "Appendix D"), (chosen[1:], "evolved individuals")):
            if not group:
                continue
            count(group[:1], config)  # compiled, warm
            start, wall = _cycles_now(), time.perf_counter()
            counts = count(group, config)
            rate = (_cycles_now() - start) / (time.perf_counter() - wall)
            report(label, len(group), counts, rate)
    print(f"yardstick: {yardstick():.3f} s")


@njit
def _cycles_now() -> int:
    return _cycles()


def report(label: str, flights_flown: int, counts: np.ndarray, rate: float) -> None:
    steps, total = counts[-1], counts[:-1].sum()
    print(
        f"{label}: {flights_flown} flight(s) of 5 trials, {steps:,} steps, "
        f"{total / steps:,.0f} cycles a step ({total / steps / rate * 1e6:.2f} µs at the "
        f"counter's {rate / 1e9:.2f} GHz)"
    )
    for part, cycles in zip(PARTS, counts[:-1], strict=True):
        print(f"  {part:24s} {cycles / steps:8,.0f} cycles  {cycles / total:6.1%}")


if __name__ == "__main__":
    main()
