"""An encounter of the guard mission (two teams of 10, 60 time units, the compiled register
machine) against a one-team flight of the same 20 vehicles for the same time, same run.

Run: .venv/bin/python benchmarks/bench_guard.py [--repeats R]
Four controllers, flown R times each (5 trials) on the same seeds, alternated so that the
machine's load falls on all alike: Appendix D alone on the baseline (the one-team flight);
Appendix D as both roles (10/10) on the baseline (the cost of roles); Appendix D as both
teams on the guard map (the cost of the two-team world: team-restricted senses,
interceptions, strikes); and two teams that sense getClosestEnemy. A guard trial ends once
no raider flies, so the ratio is also given per vehicle-step flown. Issue 35's target: an
encounter ≤ 1.3× the one-team flight. Prints CPU medians beside the yardstick.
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
from benchmarks.bench_roles import APPENDIX_D, two_trees  # noqa: E402
from benchmarks.yardstick import yardstick  # noqa: E402
from converter import convert_text  # noqa: E402
from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402

CHASE = "(vAdd getTargetPosition getClosestEnemy)"  # a tree of the guard set
AVOID = "(vSub getTargetPosition getClosestEnemy)"


def flown_steps(controller, world, config: SimConfig, seed: int) -> float:
    """Vehicle-steps flown in the 5 trials from ``seed`` (each live vehicle, each step: a
    crash, a strike or an interception ends a vehicle's, the trial's end every one's),
    counted on an untimed flight that watches every step."""
    steps = [0.0]

    def count(step: int, state) -> None:
        if step > 0:
            steps[0] += float(state.alive.sum())

    run_trials(controller, world, config, seed, 5, watcher=count)
    return steps[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    baseline, guard = load_map("baseline"), load_map("guard")
    one, teams = SimConfig(time=guard.time), SimConfig(time=guard.time, roles=(10, 10))
    cases = {
        "one team (Appendix D, baseline)": (APPENDIX_D, baseline, one),
        "two roles (Appendix D both, baseline)": (two_trees(APPENDIX_D, APPENDIX_D), baseline,
                                                  teams),
        "encounter (Appendix D both, guard)": (two_trees(APPENDIX_D, APPENDIX_D), guard, teams),
        "encounter (getClosestEnemy, guard)": (two_trees(AVOID, CHASE), guard, teams),
    }  # fmt: skip
    with tempfile.TemporaryDirectory() as folder:
        flights = {}
        for k, (label, (text, world, config)) in enumerate(cases.items()):
            path = Path(folder) / f"c{k}.py"
            path.write_text(convert_text(text))
            flights[label] = (load_controller(path), world, config)
        sticks = [yardstick(3)]
        cpu, flown = alternated(flights, args.repeats, lambda f, seed, _: flown_steps(*f, seed))
        sticks.append(yardstick(3))
    print(f"5 trials of 20 vehicles, {guard.time:g} time units, median CPU of {args.repeats}:")
    print_ratios(cpu, flown, args.repeats, "one team")
    print(f"yardstick {statistics.median(sticks) * 1e3:.2f} ms (median of {len(sticks)})")


if __name__ == "__main__":
    main()
