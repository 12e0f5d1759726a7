"""The fidelity report: our hand-coded controllers against the thesis's published figures.

Run: .venv/bin/python benchmarks/fidelity.py [--trials N] [--out docs/fidelity.md]
(`make fidelity`). Flies `handcoded` (the thesis's equation 27 written literally) and
`handcoded-unit` (its urges scaled to unit length, docs/model.md) at maximum speed 1.0, as
the thesis flew its hand-coded controller, on its five comparison configurations, N trials
each (seeds 0 … N − 1), and writes a Markdown report beside the thesis's figures
(benchmarks/reference/thesis-handcoded.toml): each measure, its ratio to the thesis's, the
crash causes and times, the crash time the thesis's own means imply, how the figures move
with each reading of the thesis's text (docs/model.md's options ``zeta``, ``center_sign``,
``tally_over``) and with the contact options, and the D of a swarm flying straight from
target to target.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import tomllib
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from primitives.atomic_write import write_atomically  # noqa: E402
from simulator import SimConfig, load_controller, load_map, run_trials  # noqa: E402
from simulator.inputs import BREVE_STEP  # noqa: E402

THESIS = ROOT / "benchmarks" / "reference" / "thesis-handcoded.toml"
CONTROLLERS = ("handcoded", "handcoded-unit")
MEASURES = ("fitness", "targets_reached", "crashes", "target_dist", "center_dist")
LABELS = {
    "fitness": "fitness F",
    "targets_reached": "targets reached R",
    "crashes": "crashes",
    "target_dist": "distance to target D",
    "center_dist": "distance to centre C",
}
BETA = 0.1
SENSITIVITY = {  # baseline-20, handcoded-unit: one contact option changed at a time
    "the model (end-of-step tests, one crash per pair, midpoint cone)": {},
    "contact_substeps = 10 (Breve's 0.005 integration step)": {"contact_substeps": 10},
    "pair_crash = both": {"pair_crash": "both"},
    "cone_extent = breve (−h/2 … +h)": {"cone_extent": "breve"},
}
# The readings of the thesis's text, each changed alone from the model, and the earlier
# model's. obstacle_sense is not among them: neither hand-coded controller senses obstacles.
READINGS = {
    "the model: ζ eq15, centring as printed, C and D over the live": {},
    "zeta = eq15-velocity": {"zeta": "eq15-velocity"},
    "zeta = capped-acceleration": {"zeta": "capped-acceleration"},
    "center_sign = toward": {"center_sign": "toward"},
    "tally_over = all": {"tally_over": "all"},
    "the earlier model: capped-acceleration and toward": {
        "zeta": "capped-acceleration",
        "center_sign": "toward",
    },
}
READING_CONFIGS = ("baseline-20", "map2-20", "map3-20")


def fly(job: tuple) -> dict:
    """One cell: a controller on a configuration, ``trials`` trials; the means and causes."""
    controller, map_name, vehicles, end, trials, changes = job
    config = SimConfig(vehicles=vehicles, time=end, max_speed=1.0)
    config = SimConfig(**{**config.to_dict(), **changes})
    start = time.perf_counter()
    results = run_trials(load_controller(controller), load_map(map_name), config, 0, trials)
    times = [r.mean_crash_time for r in results if r.mean_crash_time is not None]
    cell = {m: [getattr(r, m) for r in results] for m in MEASURES}
    cell["causes"] = [
        statistics.mean(getattr(r, f"crashes_{c}") for r in results)
        for c in ("ground", "obstacle", "vehicle")
    ]
    cell["crash_time"] = statistics.mean(times) if times else None
    cell["seconds"] = time.perf_counter() - start
    return cell


def implied_crash_time(thesis: dict, path_length: float, n_targets: int) -> tuple[float, float]:
    """From the thesis's means: CP ≈ F·(nG + 1)/(nG − R) − C − D, and the crash time t at
    which its mean crashes would cost that CP at β = 0.1: CP = β·L·crashes·(T − t)/0.05."""
    pairs = thesis["vehicles"] * n_targets
    f, r = thesis["fitness"]["mean"], thesis["targets_reached"]["mean"]
    cp = f * (pairs + 1) / (pairs - r) - thesis["center_dist"]["mean"]
    cp -= thesis["target_dist"]["mean"]
    per_crash = cp / thesis["crashes"]["mean"]
    return cp, thesis["time"] - per_crash * 0.05 / (BETA * path_length)


def comparison_table(name: str, thesis: dict, cells: dict) -> list[str]:
    lines = [f"### {name} ({thesis['vehicles']} vehicles, {thesis['map']}, T = {thesis['time']})"]
    lines += ["", "| measure | thesis | handcoded | ratio | handcoded-unit | ratio |"]
    lines += ["|---|---:|---:|---:|---:|---:|"]
    for m in MEASURES:
        ref = thesis[m]["mean"]
        row = [LABELS[m], _num(ref)]
        for c in CONTROLLERS:
            ours = statistics.mean(cells[c][m])
            ratio = ours / ref if ref else float("nan")
            mark = " ✓" if abs(ratio - 1) <= 0.25 and m != "fitness" else ""
            row += [_num(ours), f"{ratio:.2f}{mark}"]
        lines.append("| " + " | ".join(row) + " |")
    return lines


def crash_table(configs: dict, cells: dict, thesis: dict) -> list[str]:
    lines = ["| configuration | controller | ground | obstacle | vehicle | mean crash time |"]
    lines += ["| thesis's implied crash time (β = 0.1) | β that puts it at ours |"]
    lines = [lines[0][:-1] + lines[1]]
    lines.append("|---|---|---:|---:|---:|---:|---:|---:|")
    for name, (map_name, _, _) in configs.items():
        world = load_map(map_name)
        cp, t_thesis = implied_crash_time(thesis[name], world.path_length, len(world.targets))
        for c in CONTROLLERS:
            cell = cells[name][c]
            g, o, v = cell["causes"]
            t = cell["crash_time"]
            crashes = thesis[name]["crashes"]["mean"]
            lost = crashes * (thesis[name]["time"] - t) / 0.05 if t is not None else None
            beta = cp / (world.path_length * lost) if lost else None
            lines.append(
                f"| {name} | {c} | {g:.2f} | {o:.2f} | {v:.2f} | {_opt(t)} | {t_thesis:.1f} "
                f"| {_opt(beta, '.3f')} |"
            )
    return lines


def sensitivity_table(cells: dict, thesis: dict) -> list[str]:
    lines = ["| handcoded-unit, baseline-20 | targets | crashes | D | C | fitness |"]
    lines.append("|---|---:|---:|---:|---:|---:|")
    ref = thesis["baseline-20"]
    lines.append(
        "| the thesis | "
        + " | ".join(_num(ref[m]["mean"]) for m in MEASURES[1:] + MEASURES[:1])
        + " |"
    )
    for label, cell in cells.items():
        values = [statistics.mean(cell[m]) for m in MEASURES[1:] + MEASURES[:1]]
        lines.append(f"| {label} | " + " | ".join(_num(v) for v in values) + " |")
    return lines


def readings_tables(cells: dict, thesis: dict) -> list[str]:
    """One table per configuration and controller: each reading's means and their ratios to
    the thesis's, and its mean crash time."""
    lines: list[str] = []
    order = MEASURES[1:] + MEASURES[:1]
    for name in READING_CONFIGS:
        for c in CONTROLLERS:
            lines += [f"#### {name}, {c}", ""]
            lines += ["| reading | targets | crashes | D | C | fitness | mean crash time |"]
            lines.append("|---|---:|---:|---:|---:|---:|---:|")
            ref = thesis[name]
            thesis_row = " | ".join(_num(ref[m]["mean"]) for m in order)
            lines.append(f"| the thesis | {thesis_row} | – |")
            for label in READINGS:
                cell = cells[(name, c, label)]
                values = []
                for m in order:
                    ours = statistics.mean(cell[m])
                    values.append(f"{_num(ours)} ({ours / ref[m]['mean']:.2f})")
                lines.append(
                    f"| {label} | " + " | ".join(values) + f" | {_opt(cell['crash_time'])} |"
                )
            lines.append("")
    return lines


def straight_line_target_distance(map_name: str, end: float, config: SimConfig) -> float:
    """D of one vehicle flying straight at the minimum speed from the start to each target
    in turn (the next once within the target radius), then holding at the last target's
    radius: what a swarm that flew the path as a point, without a detour, would score."""
    world = load_map(map_name)
    pos, goal, total = np.array(world.start, float), 0, 0.0
    targets = np.asarray(world.targets, float)
    last = len(targets) - 1
    for _ in range(round(end / config.dt)):
        offset = targets[goal] - pos
        gap = float(np.linalg.norm(offset))
        if goal < last or gap > config.target_radius:
            pos = pos + offset / gap * config.min_speed * config.dt
        if goal < last and np.linalg.norm(targets[goal] - pos) <= config.target_radius:
            goal += 1
        total += float(np.linalg.norm(targets[goal] - pos)) * config.dt / BREVE_STEP
    return total


def _num(x: float) -> str:
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.2f}"


def _opt(x, spec: str = ".1f") -> str:
    return "–" if x is None else format(x, spec)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "fidelity.md")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    thesis = tomllib.loads(THESIS.read_text(encoding="utf-8"))
    configs = {name: (t["map"], t["vehicles"], float(t["time"])) for name, t in thesis.items()}
    jobs = {
        (name, c): (c, *configs[name], args.trials, {}) for name in configs for c in CONTROLLERS
    }
    jobs |= {
        ("sensitivity", label): ("handcoded-unit", "baseline", 20, 160.0, args.trials, changes)
        for label, changes in SENSITIVITY.items()
    }
    jobs |= {
        (name, c, label): (c, *configs[name], args.trials, changes)
        for name in READING_CONFIGS
        for c in CONTROLLERS
        for label, changes in READINGS.items()
        if changes  # the model itself is flown above
    }
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        done = dict(zip(jobs, pool.map(fly, jobs.values()), strict=True))
    seconds = time.perf_counter() - start
    cells = {name: {c: done[(name, c)] for c in CONTROLLERS} for name in configs}
    sensitivity = {label: done[("sensitivity", label)] for label in SENSITIVITY}
    readings = {
        (name, c, label): done.get((name, c, label), done[(name, c)])
        for name in READING_CONFIGS
        for c in CONTROLLERS
        for label in READINGS
    }
    straight = {
        name: straight_line_target_distance(configs[name][0], configs[name][2], SimConfig())
        for name in READING_CONFIGS
    }
    text = report(configs, cells, sensitivity, readings, straight, thesis, args.trials)
    write_atomically(args.out, text)
    print(f"wrote {args.out} ({seconds:.0f} s)")


def report(configs, cells, sensitivity, readings, straight, thesis, trials: int) -> str:
    from benchmarks.fidelity_text import render

    tables = {
        "comparison": [
            line
            for name in configs
            for line in [*comparison_table(name, thesis[name], cells[name]), ""]
        ],
        "crashes": crash_table(configs, cells, thesis),
        "sensitivity": sensitivity_table(sensitivity, thesis),
        "readings": readings_tables(readings, thesis),
    }
    return render(tables, cells, sensitivity, readings, straight, thesis, trials)


if __name__ == "__main__":
    main()
