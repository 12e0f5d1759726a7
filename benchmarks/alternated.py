"""Flights timed alternated: each flown R times on the same seeds, one after another, so
that the machine's load falls on all alike; CPU medians per evaluation (5 trials), as a
ratio to the first flight and per vehicle-step flown (a flight ends when its last vehicle
crashes, so one whose vehicles crash later flies more steps)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

from simulator import SimConfig, WorldMap, run_trials

Flight = tuple[Any, WorldMap, SimConfig]  # a loaded controller, its world, its settings


def vehicle_steps(results: list, config: SimConfig) -> float:
    """Vehicle-steps flown: each of the 20 vehicles until it crashed, or all 3,200 steps."""
    steps = round(160.0 / config.dt)
    total = 0.0
    for trial in results:
        lost = trial.crashes
        crashed_steps = (trial.mean_crash_time or 0.0) / config.dt * lost
        total += (20 - lost) * steps + crashed_steps
    return total


def steps_of_results(flight: Flight, seed: int, results: list) -> float:
    return vehicle_steps(results, flight[2])


def alternated(
    flights: dict[str, Flight],
    repeats: int,
    count: Callable[[Flight, int, list], float] = steps_of_results,
) -> tuple[dict[str, list[float]], dict[str, float]]:
    """Each flight's CPU seconds per evaluation (5 trials from seed 5r) over ``repeats``
    rounds, and its vehicle-steps summed over them (``count``: from the flight, its seed and
    its results); every kernel compiled first."""
    for controller, world, config in flights.values():
        run_trials(controller, world, config, 0, 1)
    cpu: dict[str, list[float]] = {label: [] for label in flights}
    flown: dict[str, float] = dict.fromkeys(flights, 0.0)
    for r in range(repeats):
        for label, (controller, world, config) in flights.items():
            start = time.process_time()
            results = run_trials(controller, world, config, 5 * r, 5)
            cpu[label].append(time.process_time() - start)
            flown[label] += count((controller, world, config), 5 * r, results)
    return cpu, flown


def print_ratios(cpu: dict[str, list[float]], flown: dict[str, float], repeats: int,
                 first: str) -> None:  # fmt: skip
    """Each flight's median CPU, as a ratio to the first's (named ``first``) and per
    vehicle-step flown (``flown``: summed over ``repeats`` evaluations of 5 trials)."""
    base_label = next(iter(cpu))
    base = statistics.median(cpu[base_label])
    for label, times in cpu.items():
        median = statistics.median(times)
        per_step = (median / flown[label]) / (base / flown[base_label])
        print(f"  {label}: {median * 1e3:.1f} ms, {median / base:.2f}× {first}; "
              f"{per_step:.2f}× a vehicle-step "
              f"({flown[label] / repeats / 5:,.0f} vehicle-steps a trial)")  # fmt: skip
