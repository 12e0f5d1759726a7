"""A study's runs judged by their fronts as well as by their champions (the nsga2 study,
issue 34): each run's final population reduced to its non-dominated members by the four
objectives (gp.run.front), and their hypervolume (gp.experiments.hypervolume) against one
reference point, fixed for the study by its seeds before any arm evolved:

- the reference: every vehicle crashed (the worst there is), for C and D the worst any
  flown member of the initial populations scored (run r of every arm starts from the same
  one, so every arm's runs share it), and 0 targets reached;
- the ideal: 0 for each minimised objective, and every vehicle at every target of the map
  for targets reached (vehicles × targets: no trial can reach more).

Arms are paired by seed, as for the fitness: the Wilcoxon signed-rank test of each arm's
uncovered share (1 − hypervolume, lower is better) against the first arm's.
"""

from __future__ import annotations

import csv
import statistics
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from gp.engine.objectives import NAMES, WEIGHTS
from gp.experiments.hypervolume import hypervolume
from gp.experiments.paired import paired_against
from gp.run.checkpoint import load
from gp.run.front import final_members, front_of
from simulator import load_map

if TYPE_CHECKING:
    from run_study import ArmResult


@dataclass(frozen=True)
class Corners:
    reference: tuple[float, ...]
    ideal: tuple[float, ...]


def corners_of(arms: list[ArmResult]) -> Corners:
    """The study's reference and ideal points (the module's docstring says which)."""
    worst = dict.fromkeys(NAMES, 0.0)
    summary = arms[0].runs[0].summary
    vehicles = float(summary["vehicles"])
    for run in (r for a in arms for r in a.runs):
        params = tomllib.loads((run.path / "params.toml").read_text())
        for row in _initial_rows(run.path, float(params["worst_fitness"])):
            worst = {name: max(worst[name], row[name]) for name in NAMES}
    if not worst["center_dist"] > 0 < worst["target_dist"]:
        sys.exit("fronts: no flown member of the initial populations to fix the reference by")
    worst |= {"crashes": vehicles, "targets_reached": 0.0}
    most = vehicles * len(load_map(summary["map"]).targets)
    ideal = tuple(most if weight > 0 else 0.0 for weight in WEIGHTS)
    return Corners(tuple(worst[name] for name in NAMES), ideal)


def front_hypervolume(run: Path, corners: Corners) -> tuple[float, int]:
    """The run's final front's hypervolume, and how many members the front holds."""
    members = final_members(load(run / "checkpoint.json").state)
    front = front_of(members, NAMES)
    points = [m.objectives for m in front]
    return hypervolume(points, WEIGHTS, corners.reference, corners.ideal), len(front)


def fronts_section(arms: list[ArmResult]) -> str:
    corners = corners_of(arms)
    measured = {a.arm.name: {r.summary["seed"]: front_hypervolume(r.path, corners) for r in a.runs}
                for a in arms}  # fmt: skip
    names = ", ".join(NAMES)
    lines = ["## The arms' fronts", "",
             f"Each run's final population reduced to its non-dominated members by ({names}), "
             "and their hypervolume: the share of the box between the ideal point and a "
             "reference point fixed by the study's initial populations that the front "
             "dominates (higher is better; examples/studies/fronts.py says how the two "
             "points are chosen). Reference "
             f"{_point(corners.reference)}, ideal {_point(corners.ideal)}. Paired by seed "
             "with the first arm: the two-sided Wilcoxon signed-rank test of the uncovered "
             "share (1 − hypervolume), Holm over the other arms; \"better in\" counts the "
             "seeds where the arm's hypervolume is the higher, the share of seeds higher is the "
             "paired A12 of the hypervolume (above 0.5 the arm's fronts cover more); "
             "\"detectable\" as above.", "",
             "| arm | n | median hypervolume | mean | median front size | better in | "
             "median difference | share of seeds higher | Wilcoxon p (Holm) | detectable |",
             "|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    uncovered = {name: {s: 1.0 - hv for s, (hv, _) in runs.items()}
                 for name, runs in measured.items()}  # fmt: skip
    first, *others = uncovered
    tested = paired_against(uncovered[first], {a: uncovered[a] for a in others})
    paired = {p.arm: p for p in tested}
    for name, runs in measured.items():
        volumes = [hv for hv, _ in runs.values()]
        size = statistics.median(n for _, n in runs.values())
        p = paired.get(name)
        tests = ["—"] * 5 if p is None else [
            str(p.better_in), f"{-p.median_difference:.4f}", f"{1 - p.a12:.2f}", _p(p.p_holm),
            str(p.detectable or "–")]  # fmt: skip
        cells = [name, str(len(volumes)), f"{statistics.median(volumes):.4f}",
                 f"{statistics.fmean(volumes):.4f}", f"{size:g}", *tests]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines + [""])


def _initial_rows(run: Path, failed: float) -> list[dict[str, float]]:
    """The objectives of the initial population's flown members (failures left out: their
    objectives are the failure's, not a flight's)."""
    with open(run / "evolution.csv", newline="") as handle:
        rows = [r for r in csv.DictReader(handle) if r["origin"] == "init"]
    return [{n: float(r[n]) for n in NAMES} for r in rows if float(r["fitness"]) < failed]


def _point(values: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{v:,.0f}" if abs(v) >= 100 else f"{v:g}" for v in values) + ")"


def _p(p: float | None) -> str:
    return "–" if p is None else ("< 0.0001" if p < 0.0001 else f"{p:.4f}")
