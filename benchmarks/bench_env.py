"""One step of the learning environments (simulator/env.py) for a swarm of 20, in µs of our
time: the policy's excluded (its actions are drawn before the clock starts).

Run: .venv/bin/python benchmarks/bench_env.py [--steps N] [--repeats R]
Prints, for the Gymnasium environment (the swarm's arrays) and the PettingZoo one (a dict
per agent), the median over R repeats of the mean time of a step over N steps of a random
policy on the baseline map (a flight long enough never to end), beside the yardstick timed
in the same run. The figure to hold against is gym-pybullet-drones' published ≈ 5 kHz for
one drone (200 µs a step).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.yardstick import yardstick  # noqa: E402
from simulator.config import SimConfig  # noqa: E402
from simulator.env import SwarmEnv, SwarmParallelEnv  # noqa: E402

VEHICLES = 20
CONFIG = SimConfig(vehicles=VEHICLES, time=1e5, max_speed=1.0)  # never truncated here


def gym_steps(steps: int, rng: np.random.Generator) -> float:
    env = SwarmEnv("baseline", CONFIG)
    env.reset(seed=int(rng.integers(2**31)))
    actions = rng.uniform(-1, 1, (steps, VEHICLES, 3))
    for action in actions[:100]:  # warm: the kernels bound, the caches filled
        env.step(action)
    start = time.perf_counter()
    for action in actions:
        env.step(action)
    return (time.perf_counter() - start) / steps


def parallel_steps(steps: int, rng: np.random.Generator) -> float:
    env = SwarmParallelEnv("baseline", CONFIG)
    env.reset(seed=int(rng.integers(2**31)))
    drawn = rng.uniform(-1, 1, (steps, VEHICLES, 3))
    actions = [dict(zip(env.possible_agents, step, strict=True)) for step in drawn]
    for action in actions[:100]:
        env.step({a: action[a] for a in env.agents})
    start = time.perf_counter()
    for action in actions:
        env.step({a: action[a] for a in env.agents})  # as a caller does: the live agents'
    return (time.perf_counter() - start) / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    gym, parallel, sticks = [], [], []
    for _ in range(args.repeats):
        sticks.append(yardstick(3))
        gym.append(gym_steps(args.steps, rng))
        parallel.append(parallel_steps(args.steps, rng))
    print(f"yardstick {statistics.median(sticks) * 1e3:.2f} ms (median of {args.repeats})")
    for name, times in (("SwarmEnv (Gymnasium)", gym), ("SwarmParallelEnv (PettingZoo)", parallel)):
        median = statistics.median(times)
        rate = f"{1 / median:,.0f} steps/s"
        print(f"{name}: {median * 1e6:.1f} µs a step of {VEHICLES} vehicles ({rate}), "
              f"median of {args.repeats} × {args.steps} steps")  # fmt: skip


if __name__ == "__main__":
    main()
