"""Regenerate one study of docs/experiments/ (or all): its runs, its flights, its report.

    .venv/bin/python examples/studies/run_study.py noise        # or conditional, bloat, nsga2,
    .venv/bin/python examples/studies/run_study.py all          # islands, physics,
                                                                # heterogeneous; all: them all
    .venv/bin/python examples/studies/run_study.py all --smoke  # tiny runs in runs/studies-smoke
                                                                # and docs in its docs/, to try
                                                                # the script (about 2 min)
    .venv/bin/python examples/studies/run_study.py initial-tests  # the thesis's tests 1–4
                                                                # (initial_tests.py; not in all)
    .venv/bin/python examples/studies/run_study.py missions     # issue 21's missions
                                                                # (missions.py; not in all)

1. Each arm is a ``gp multirun`` in runs/studies/ARM (studies.py says which); a finished
   arm is reused (runs are functions of their parameters and seeds: remaking one gives
   the same files), an interrupted one resumed.
2. Each run is judged by its champion (its best of run, for runs made before champions)
   on its validation trials (100, fresh): its summary.json's figure when the run was
   evolved under the flight's settings, else ``simulate`` re-flies it on the same seeds
   under them.
3. ``gp compare`` flies each arm's best (by that figure) with ``handcoded`` and
   ``handcoded-unit`` (maximum speed 1.0) on the study's configurations, 100 trials.
4. docs/experiments/OPTION.md's generated part is rewritten (the text outside the
   markers is kept), with its charts in docs/experiments/OPTION/. The time each step took
   is printed, not written there: a page must not change with the machine that made it.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import initial_tests  # noqa: E402
import missions  # noqa: E402
from studies import (  # noqa: E402
    FULL,
    SMOKE,
    STUDIES,
    Arm,
    Flight,
    Scale,
    Study,
    judged_fitness,
    judged_module,
)
from study_report import write_doc  # noqa: E402

from gp.simulate_command import split_settings  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


@dataclass
class RunResult:
    arm: str
    index: int
    path: Path
    summary: dict
    judged: dict[str, float]  # flight name -> mean fitness on 100 fresh trials


@dataclass
class ArmResult:
    arm: Arm
    path: Path
    seconds: float  # the multirun's wall time when it was made
    reused: bool
    command: list[str]
    runs: list[RunResult]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=[*STUDIES, "all", initial_tests.NAME, missions.NAME])
    parser.add_argument("--runs", type=int, help="runs per arm [default: 6, smoke 2]")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--root", type=Path, help="[default: runs/studies, runs/studies-smoke]")
    parser.add_argument("--docs", type=Path, help="[default: docs/experiments, ROOT/docs]")
    parser.add_argument("--smoke", action="store_true", help="tiny runs, to try the script")
    args = parser.parse_args()
    scale = SMOKE if args.smoke else FULL
    if args.runs:
        scale = dataclasses.replace(scale, runs=args.runs)
    # tiny runs apart: a finished arm is reused, and a smoke arm must never stand for a real
    # one; nor may a smoke page replace a real one
    root = args.root or ROOT / "runs" / ("studies-smoke" if args.smoke else "studies")
    docs = args.docs or (root / "docs" if args.smoke else ROOT / "docs" / "experiments")
    try:
        if args.study == initial_tests.NAME:  # the thesis's presets at their own size: no arms
            runs = args.runs or (2 if args.smoke else 3)
            smoke = initial_tests.SMOKE if args.smoke else ()
            initial_tests.run(runs, args.workers, root, docs, smoke)
        elif args.study == missions.NAME:  # a map each: its own comparison, no default arm
            missions.run(scale.runs, args.workers, root, docs, FULL.preset, args.smoke)
        else:
            for name in STUDIES if args.study == "all" else [args.study]:
                run_study(STUDIES[name], scale, args.workers, root, docs)
    except subprocess.CalledProcessError as exc:  # the program has said why
        sys.exit(f"{args.study}: {Path(exc.cmd[0]).name} failed (exit {exc.returncode}); "
                 "run the study again to go on from what is made")  # fmt: skip


def run_study(study: Study, scale: Scale, workers: int, root: Path, docs: Path) -> None:
    started = time.monotonic()
    arms = [make_arm(arm, scale, workers, root) for arm in study.arms]
    for arm in arms:
        arm.runs = [judge(study, arm.arm, i, arm.path / f"run-{i:03d}") for i in range(scale.runs)]
    compare_dir = root / f"{study.name}-compare"
    compare_command, compare_seconds = compare(study, arms, workers, compare_dir, scale)
    if study.pictures:
        draw_bests(study, arms, docs / study.name)
    write_doc(study, arms, compare_dir, compare_command, docs, scale)
    made = [f"{a.arm.name} {a.seconds / 60:.1f} min" + (" (reused)" if a.reused else "")
            for a in arms]  # fmt: skip
    print(f"{study.name}: arms {', '.join(made)}; gp compare {compare_seconds / 60:.1f} min; "
          f"this call {(time.monotonic() - started) / 60:.1f} min; {docs / study.name}.md",
          file=sys.stderr)  # fmt: skip


def make_arm(arm: Arm, scale: Scale, workers: int, root: Path) -> ArmResult:
    path = root / arm.name
    command = arm.command(scale.runs, workers, _shown(path), scale)
    timing = path / "study-time.json"
    if timing.is_file():
        return ArmResult(arm, path, json.loads(timing.read_text())["seconds"], True, command, [])
    started = time.monotonic()
    if (path / "multirun.json").is_file():
        _run(["gp", "multirun", "--resume", str(path), "--workers", str(workers)])
    else:
        _run(command)
    seconds = time.monotonic() - started
    timing.write_text(json.dumps({"seconds": seconds}) + "\n")
    return ArmResult(arm, path, seconds, False, command, [])


def judge(study: Study, arm: Arm, index: int, run: Path) -> RunResult:
    summary = json.loads((run / "summary.json").read_text())
    evolved_under = tomllib.loads((run / "params.toml").read_text())["simulate_settings"]
    judged = {}
    for flight in study.flights:
        if _same(flight.settings, evolved_under) and not flight.map:
            judged[flight.name] = judged_fitness(summary)
        else:
            judged[flight.name] = refly(run, summary, flight)
    return RunResult(arm.name, index, run, summary, judged)


def refly(run: Path, summary: dict, flight: Flight) -> float:
    """The run's champion (else best) on its validation trials, under the flight's
    settings."""
    cached = run / f"refly-{flight.name}.json"
    if not cached.is_file():
        _run(["simulate", *refly_args(run, summary, flight, cached)], quiet=True)
    return float(json.loads(cached.read_text())["fitness"])


def refly_args(run: Path, summary: dict, flight: Flight, out: Path) -> list[str]:
    """simulate's arguments for :func:`refly`, its JSON written to ``out``."""
    where = ["--map", flight.map] if flight.map else ["--map", summary["map"], "--time",
                                                      repr(summary["time"])]  # fmt: skip
    return [str(judged_module(run)), *where, "--trials", str(summary["validation_trials"]),
            "--seed", str(summary["validation_seed"]), "--vehicles", str(summary["vehicles"]),
            "--json", "--out", str(out), *flight_settings(run, flight)]  # fmt: skip


def flight_settings(run: Path, flight: Flight) -> list[str]:
    """simulate's ``--set``s to fly ``run`` on ``flight``: the run's roles (a run of roles
    brings its own), then the flight's settings; each parameter once, the flight's value
    winning (a heterogeneous flight's roles=15/5 repeated the run's)."""
    settings: dict[str, str] = {}
    roles = tomllib.loads((run / "params.toml").read_text()).get("roles", [])
    if roles:
        settings["roles"] = "roles=" + "/".join(map(str, roles))
    for setting in split_settings(flight.settings):
        settings[setting.partition("=")[0].strip()] = setting
    return [word for setting in settings.values() for word in ("--set", setting)]


# (controller, label, maximum speed): the hand-coded at the thesis's speed and at the
# evolved controllers' (issue 34: no comparison at unequal speeds alone)
HAND_CODED = (
    ("handcoded", "handcoded", 1.0),
    ("handcoded-unit", "handcoded-unit", 1.0),
    ("handcoded", "handcoded-2.0", 2.0),
    ("handcoded-unit", "handcoded-unit-2.0", 2.0),
)


def compare(
    study: Study, arms: list[ArmResult], workers: int, out: Path, scale: Scale
) -> tuple[list[str], float]:
    """gp compare of each arm's best run (by the judged flight) and the hand-coded ones."""
    command = compare_command(study, arms, workers, out, scale)
    started = time.monotonic()
    _run(command)
    return command, time.monotonic() - started


def compare_command(
    study: Study, arms: list[ArmResult], workers: int, out: Path, scale: Scale
) -> list[str]:
    bests = [min(a.runs, key=lambda r: (r.judged[study.judged_on], r.index)) for a in arms]
    controllers = [str(_shown(r.path)) for r in bests] + [c for c, _, _ in HAND_CODED]
    labels = [a.arm.name for a in arms] + [label for _, label, _ in HAND_CODED]
    command = ["gp", "compare", *controllers]
    for label in labels:
        command += ["--label", label]
    for _, label, speed in HAND_CODED:  # the thesis's 1.0 beside the evolved's own 2.0
        command += ["--max-speed", f"{label}={speed}"]
    return command + ["--configs", str(_shown(study.configs)), *scale.compare, "--workers",
                      str(workers), "--out", str(_shown(out)), "--force"]  # fmt: skip


def draw_bests(study: Study, arms: list[ArmResult], folder: Path) -> None:
    """Each arm's best run (as gp compare flies it) on the judged flight's trial from seed
    0, drawn to folder/best-ARM.png (with the run's roles, where it has them)."""
    flight = next(f for f in study.flights if f.name == study.judged_on)
    folder.mkdir(parents=True, exist_ok=True)
    for arm in arms:
        best = min(arm.runs, key=lambda r: (r.judged[study.judged_on], r.index))
        picture = folder / f"best-{arm.arm.name}.png"
        _run(["simulate", *picture_args(best, flight, picture)], quiet=True)


def picture_args(best: RunResult, flight: Flight, picture: Path) -> list[str]:
    """simulate's arguments for :func:`draw_bests`' picture of ``best``."""
    return [str(judged_module(best.path)), "--map", flight.map or best.summary["map"],
            "--trials", "1", "--seed", "0", "--render", str(picture),
            *flight_settings(best.path, flight)]  # fmt: skip


def _run(command: list[str], quiet: bool = False) -> None:
    program = str(BIN / command[0])
    print("$ " + " ".join(command), file=sys.stderr)
    output = subprocess.DEVNULL if quiet else None
    subprocess.run([program, *command[1:]], check=True, cwd=ROOT, stdout=output, env=os.environ)


def _shown(path: Path) -> Path:
    """``path`` relative to the repository when it is inside it (commands as printed)."""
    return path.relative_to(ROOT) if path.is_relative_to(ROOT) else path


def _same(a: str, b: str) -> bool:
    return split_settings(a) == split_settings(b)


if __name__ == "__main__":
    main()
