"""``gp arms``: gp multirun directories (arms) compared by their runs' champions.

Each run is judged by its champion's figure on its validation trials (summary.json's
``champion_fitness``; its best of run's, ``validated_fitness``, for a run without a
champion): fresh trials no evaluation used. Run r of ``gp multirun`` has seed SEED + r,
and two runs of one seed start from the same initial population and are validated on the
same trials, so arms that share seeds are **paired**: each arm is compared with the first
by the two-sided Wilcoxon signed-rank test over the seeds both have, with the paired A12
(the share of seeds where the arm's figure is the higher) and the fewest seeds that must
favour one arm for a result to be significant (:mod:`gp.experiments.paired`). An arm that
shares no seed with the first is compared unpaired (Mann–Whitney U, A12). Holm's
correction runs over every arm compared (docs/model.md §10).
"""

from __future__ import annotations

import json
import math
import re
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gp.errors import GPError
from gp.experiments.effects import a12, holm, mann_whitney
from gp.experiments.paired import FEWEST_PAIRS, paired_against
from gp.experiments.stats import ALPHA, detectable_pairs
from gp.run.rundir import MULTIRUN_PLAN, is_multirun

# what must agree for two arms' figures to be comparable: the trials they are judged on
JUDGED_ON = ("map", "vehicles", "time", "validation_trials")
RUN_NAME = re.compile(r"run-\d+")  # gp multirun's run-RRR


@dataclass(frozen=True)
class Arm:
    label: str
    figures: dict[int, float]  # seed -> the run's figure on its fresh trials
    judged_on: tuple[Any, ...]  # JUDGED_ON's values
    by: str  # "champion", "best of run" or "champion, else best of run"


def read_arm(folder: Path, label: str) -> Arm:
    """The finished runs of the multirun in ``folder``; GPError if it is none, or a run was
    judged on no fresh trials or on other trials than the others."""
    if not is_multirun(folder):
        raise GPError(f"{folder}: expected a gp multirun directory (with {MULTIRUN_PLAN})")
    figures: dict[int, float] = {}
    judged_on: set[tuple[Any, ...]] = set()
    kinds: set[str] = set()
    for run in sorted(r for r in folder.glob("run-*") if RUN_NAME.fullmatch(r.name)):
        summary = _summary(run)
        if summary is None:
            continue  # not finished: left out
        figure, kind = _figure(summary, run)
        seed = summary["seed"]
        if seed in figures:
            raise GPError(f"{run}: seed {seed} again (a run of {folder} has it already): "
                          "expected one run a seed")  # fmt: skip
        figures[seed] = figure
        judged_on.add(tuple(summary.get(key) for key in JUDGED_ON))
        kinds.add(kind)
    if not figures:
        raise GPError(f"{folder}: expected finished runs (run-NNN/summary.json), found none")
    if len(judged_on) > 1:
        raise GPError(f"{folder}: its runs are judged on different trials ({_shown(judged_on)})")
    by = kinds.pop() if len(kinds) == 1 else "champion, else best of run"
    return Arm(label, figures, judged_on.pop(), by)


def compare_arms(arms: list[Arm]) -> list[dict[str, Any]]:
    """One row per arm: its runs' spread, and for every arm after the first its test
    against the first. GPError for fewer than two arms, or arms judged on other trials."""
    if len(arms) < 2:
        raise GPError(f"expected at least two multirun directories to compare, got {len(arms)}")
    labels = [arm.label for arm in arms]
    if len(set(labels)) < len(labels):
        raise GPError(f"expected a label for each arm of its own, got {', '.join(labels)}")
    first = arms[0]
    for arm in arms[1:]:
        if arm.judged_on != first.judged_on:
            raise GPError(
                f"{arm.label} is judged on {_named(arm.judged_on)}, {first.label} on "
                f"{_named(first.judged_on)}: expected the same trials for both"
            )
    tests = [_test(arm, first) for arm in arms[1:]]
    tested = [i for i, t in enumerate(tests) if t["p"] is not None]
    adjusted = dict(zip(tested, holm([tests[i]["p"] for i in tested]), strict=True))
    rows = [_spread(first) | {"test": "reference"}]
    for i, (arm, test) in enumerate(zip(arms[1:], tests, strict=True)):
        test["p_holm"] = adjusted.get(i)
        if test["test"] == "Wilcoxon signed-rank" and test["p"] is not None:
            test["detectable"] = detectable_pairs(test["pairs"], len(tested))
        rows.append(_spread(arm) | test)
    return rows


def _test(arm: Arm, first: Arm) -> dict[str, Any]:
    seeds = sorted(set(arm.figures) & set(first.figures))
    if seeds:
        p = paired_against(first.figures, {arm.label: arm.figures})[0]
        return {"test": "Wilcoxon signed-rank", "pairs": p.pairs, "better_in": p.better_in,
                "median_difference": p.median_difference, "a12": p.a12, "p": p.p,
                "detectable": None}  # fmt: skip
    a, b = list(arm.figures.values()), list(first.figures.values())
    p_value = mann_whitney(a, b).p if len(a) >= 2 and len(b) >= 2 else None
    return {"test": "Mann–Whitney U (no seed shared)", "pairs": 0, "better_in": None,
            "median_difference": statistics.median(a) - statistics.median(b),
            "a12": a12(a, b), "p": p_value, "detectable": None}  # fmt: skip


def _spread(arm: Arm) -> dict[str, Any]:
    values = list(arm.figures.values())
    return {"arm": arm.label, "runs": len(values), "judged_by": arm.by,
            "median": statistics.median(values), "mean": statistics.fmean(values),
            "best": min(values), "worst": max(values)}  # fmt: skip


def arms_table(rows: list[dict[str, Any]]) -> str:
    """The rows as a Markdown table, the first arm the reference."""
    head = ["arm", "runs", "judged by", "median", "mean", "best", "worst", "test", "pairs",
            "better in", "median difference", "A12", "p", "Holm p", "detectable"]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["arm"], str(r["runs"]), r["judged_by"], *(_n(r[k]) for k in
                 ("median", "mean", "best", "worst")), r["test"]]  # fmt: skip
        if r["test"] != "reference":
            cells += [
                str(r["pairs"]),
                _opt(r["better_in"]),
                _n(r["median_difference"]),
                f"{r['a12']:.2f}",
                _p(r["p"]),
                _p(r["p_holm"]),
                _opt(r["detectable"]),
            ]
        else:
            cells += ["—"] * 7
        lines.append("| " + " | ".join(cells) + " |")
    note = _untested(rows[1:])
    return "\n".join(lines) + "\n" + (f"\n{note}\n" if note else "")


def _untested(rows: list[dict[str, Any]]) -> str:
    """Why an arm's p, Holm p and detectable are – : one line, or "" when every arm was
    tested."""
    why = []
    if any(r["p"] is None and r["test"] == "Wilcoxon signed-rank" for r in rows):
        why.append(f"an arm of fewer than {FEWEST_PAIRS} pairs with the first is not tested "
                   f"(no result could be significant at {ALPHA * 100:g} %)")  # fmt: skip
    if any(r["p"] is None and r["test"] != "Wilcoxon signed-rank" for r in rows):
        why.append("an arm that shares no seed with the first is tested only with 2 runs or "
                   "more in each")  # fmt: skip
    return f"p, Holm p and detectable –: {'; '.join(why)}" if why else ""


def _summary(run: Path) -> dict[str, Any] | None:
    path = run / "summary.json"
    if not path.is_file():
        return None
    try:
        summary = json.loads(path.read_text())
        seed = summary["seed"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise GPError(f"unreadable {path}: {exc}") from None
    if type(seed) is not int:  # not a bool, nor a float that int() would cut
        raise GPError(f"{path}: seed {seed!r}: expected a whole number")
    return summary


def _figure(summary: dict[str, Any], run: Path) -> tuple[float, str]:
    """The champion's figure, else (a run without a champion) the best of run's."""
    for key, kind in (("champion_fitness", "champion"), ("validated_fitness", "best of run")):
        value = summary.get(key)
        if value is None:
            continue
        if type(value) not in (int, float) or not math.isfinite(value):
            raise GPError(f"{run / 'summary.json'}: {key} {value!r}: expected a finite number")
        return float(value), kind
    raise GPError(
        f"{run}: expected a figure on fresh trials (champion_fitness or validated_fitness "
        "in summary.json), found none: a run of validation_trials = 0 cannot be judged"
    )


def _named(values: tuple[Any, ...]) -> str:
    return ", ".join(f"{k} {v}" for k, v in zip(JUDGED_ON, values, strict=True))


def _shown(kinds: set[tuple[Any, ...]]) -> str:
    return "; ".join(sorted(_named(k) for k in kinds))


def _n(value: float) -> str:
    return f"{value:,.0f}" if abs(value) >= 100 else f"{value:.3g}"


def _p(p: float | None) -> str:
    return "–" if p is None else f"{p:.3g}"


def _opt(value: int | None) -> str:
    return "–" if value is None else str(value)
