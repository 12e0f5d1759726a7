"""The generated part of docs/experiments/OPTION.md and its charts (see run_study.py)."""

from __future__ import annotations

import csv
import shutil
import statistics
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from fronts import fronts_section
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from studies import Scale, Study

from gp.experiments.paired import paired_against
from gp.plots.fitness import trailing_mean
from primitives.atomic_write import write_atomically
from primitives.png import png_bytes

if TYPE_CHECKING:
    from run_study import ArmResult

BEGIN, END = "<!-- begin generated: run_study.py -->", "<!-- end generated -->"
CHARTS = ("fitness", "crashes", "targets_reached")
MEASURES = ("fitness", "targets_reached", "crashes", "target_dist", "center_dist")


def write_doc(study: Study, arms: list[ArmResult], compare_dir: Path, compare_command: list[str],
              docs: Path, scale: Scale) -> None:  # fmt: skip
    folder = docs / study.name
    folder.mkdir(parents=True, exist_ok=True)
    for chart in CHARTS:
        shutil.copyfile(compare_dir / f"{chart}.png", folder / f"compare-{chart}.png")
    shutil.copyfile(compare_dir / "report.md", folder / "compare-report.md")
    write_atomically(folder / "runs.png", runs_chart(study, arms))
    sections = [
        _what(study, arms, compare_command, scale.preset),
        _runs_table(study, arms),
        _arms_table(study, arms),
        *([fronts_section(arms)] if study.fronts else []),
        _compare_tables(study, compare_dir),
    ]
    block = "\n".join([BEGIN, "", *sections, END])
    path = docs / f"{study.name}.md"
    text = path.read_text() if path.is_file() else f"# {study.name}\n\n{BEGIN}\n{END}\n"
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    write_atomically(path, head + block + tail)


def _what(study: Study, arms: list[ArmResult], compare_command: list[str],
          preset: tuple[str, ...]) -> str:  # fmt: skip
    runs = len(arms[0].runs)
    first, last = (arms[0].runs[i].summary["seed"] for i in (0, -1))
    s = arms[0].runs[0].summary
    lines = ["## What was run", "", f"*{study.question}*", ""]
    lines += [f"Each arm is `gp multirun` of {runs} runs (seeds {first}–{last}) of "
              f"`{' '.join(preset)}` (population {s['population']}, {s['evaluations']} "
              f"evaluations, {s['trials']} trials each, map {s['map']}, {s['vehicles']} "
              f"vehicles, {s['time']:g} time units) with the arm's options:", ""]  # fmt: skip
    lines += ["| arm | what | options |", "|---|---|---|"]
    lines += [f"| {a.arm.name} | {a.arm.what} | `{' '.join(_quoted(list(a.arm.options))) or '—'}` |"
              for a in arms]  # fmt: skip
    lines += ["", f"Regenerate: `.venv/bin/python examples/studies/run_study.py {study.name}`, "
              "which runs:", "", "```"]  # fmt: skip
    lines += [" ".join(_quoted(a.command)) for a in arms] + [" ".join(compare_command), "```", ""]
    lines += ["The default arm is made once and reused by the other studies; "
              "docs/performance.md says how long a study takes.", ""]  # fmt: skip
    return "\n".join(lines)


def _quoted(command: list[str]) -> list[str]:
    return [f"'{w}'" if " " in w or "," in w else w for w in command]


def _runs_table(study: Study, arms: list[ArmResult]) -> str:
    flights = [f.name for f in study.flights]
    fresh = arms[0].runs[0].summary["validation_trials"]
    lines = [f"## Each run's best on {fresh} fresh trials", ""]
    trials, window = arms[0].runs[0].summary["trials"], _window(arms)
    lines += [f"Best-of-run fitness is on its {trials} evaluation trials (optimistic: it won "
              "on them); "
              f"the validated figures fly the run's champion (its best of run, for runs made "
              f"before champions) on {fresh} trials no evaluation used (summary.json's "
              "figure, or re-flown on the same seeds under the flight's settings). "
              "Lower is better.", ""]  # fmt: skip
    header = ["arm", "run", f"best of run ({trials} trials)",
              *[f"validated, {f}" for f in flights], "size", "depth",
              f"mean size, last {window} evaluations"]  # fmt: skip
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for arm in arms:
        for run in arm.runs:
            s = run.summary
            cells = [arm.arm.name, str(run.index), _n(s["best_fitness"])]
            cells += [_n(run.judged[f]) for f in flights]
            cells += [str(s["best_size"]), str(s["best_depth"])]
            cells.append(f"{np.mean(_column(run.path, 'size')[-window:]):.1f}")
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines + [""])


def _arms_table(study: Study, arms: list[ArmResult]) -> str:
    lines = ["## The arms compared, paired by seed", ""]
    lines += ["Run r of every arm has seed SEED + r and starts from the same initial "
              "population, so each arm's validated fitnesses are paired seed by seed with the "
              "default arm's: the two-sided Wilcoxon signed-rank test (p Holm-corrected over "
              "the study's option arms), the paired A12 (the share of seeds where the arm's "
              "figure is the higher: below 0.5 the arm is better) and \"detectable\", the "
              "fewest seeds of n that must favour one arm for any result to reach p < 0.05 "
              "after Holm (–: too few seeds for any). A \"not shown\" below that is not "
              "\"none\".", ""]  # fmt: skip
    header = ["flight", "arm", "n", "mean", "median", "std", "better in", "median difference",
              "paired A12", "Wilcoxon p (Holm)", "detectable"]  # fmt: skip
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for flight in (f.name for f in study.flights):
        by_seed = [{r.summary["seed"]: r.judged[flight] for r in a.runs} for a in arms]
        paired = paired_against(by_seed[0], dict(zip([a.arm.name for a in arms[1:]],
                                                     by_seed[1:], strict=True)))  # fmt: skip
        for i, arm in enumerate(arms):
            values = list(by_seed[i].values())
            p = paired[i - 1] if i else None
            tests = ["—"] * 5 if p is None else [
                str(p.better_in), _n(p.median_difference), f"{p.a12:.2f}", _p(p.p_holm),
                str(p.detectable or "–")]  # fmt: skip
            spread = (statistics.fmean(values), statistics.median(values), statistics.stdev(values))
            cells = [flight, arm.arm.name, str(len(values)), *(_n(v) for v in spread), *tests]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines + [""])


def _compare_tables(study: Study, compare_dir: Path) -> str:
    summary = _read_csv(compare_dir / "summary.csv")
    tests = _read_csv(compare_dir / "ttests.csv")
    trials = int(summary[0]["n"])
    lines = ["## gp compare: each arm's best run with the hand-coded controllers", ""]
    lines += [f"Each arm's best run by its validated fitness on {study.judged_on}, flown with "
              "`handcoded` and `handcoded-unit` at maximum speed 1.0, as the thesis flew them, "
              "and (where the row says 2.0; runs compared before issue 34 lack them) at 2.0, the "
              f"evolved's speed, on {trials} trials from seed 0, every controller on the same "
              "starts, so that the controllers are compared paired by trial (Wilcoxon signed-rank, "
              "Holm over the pairs; paired A12 the share of trials where a's fitness is the "
              "higher), the unpaired tests beside. Mean (sample std) per trial; A12 = "
              "P(a's fitness > b's), so below 0.5 a is better (unlike the table above, where "
              "it is the arm's chance to beat the default); the full report with every "
              "statistic: "
              f"[compare-report.md]({study.name}/compare-report.md).", ""]  # fmt: skip
    for flight in (f.name for f in study.flights):
        lines += [f"**{flight}**", "", "| controller | " + " | ".join(MEASURES) + " |",
                  "|---|" + "---|" * len(MEASURES)]  # fmt: skip
        cells = {
            (r["controller"], r["measure"]): r for r in summary if r["configuration"] == flight
        }
        for controller in dict.fromkeys(r["controller"] for r in summary):
            row = [_mean_std(cells[controller, m]) for m in MEASURES]
            lines.append(f"| {controller} | " + " | ".join(row) + " |")
        lines += ["", "| fitness: a vs b | mean a | mean b | Wilcoxon p by trial (Holm) | "
                  "paired A12 | paired verdict (95 %) | Welch p (Holm) | MW p (Holm) | A12 |",
                  "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for t in (t for t in tests if t["configuration"] == flight and t["measure"] == "fitness"):
            paired = (  # a comparison made before the paired test has none: "–"
                [_p(float(t["wx_p_holm"])), f"{float(t['paired_a12']):.2f}", t["paired_verdict"]]
                if t.get("wx_p_holm") else ["–", "–", "–"]
            )  # fmt: skip
            lines.append(f"| {t['controller_a']} vs {t['controller_b']} | {_n(float(t['mean_a']))} "
                         f"| {_n(float(t['mean_b']))} | {' | '.join(paired)} | "
                         f"{_p(float(t['p_holm']))} | {_p(float(t['mw_p_holm']))} | "
                         f"{float(t['a12']):.2f} ({t['a12_magnitude']}) |")  # fmt: skip
        lines.append("")
    if study.pictures:
        lines += [
            f"**Each arm's best on {study.judged_on}**, the trial from seed 0 (trails "
            "coloured by role):",
            "",
        ]
        lines += [f"![{arm.name}]({study.name}/best-{arm.name}.png)" for arm in study.arms]
        lines += [""]
    lines += [f"![fitness]({study.name}/compare-fitness.png)",
              f"![crashes]({study.name}/compare-crashes.png)",
              f"![targets reached]({study.name}/compare-targets_reached.png)", "",
              f"![runs]({study.name}/runs.png)", ""]  # fmt: skip
    return "\n".join(lines)


def runs_chart(study: Study, arms: list[ArmResult]) -> bytes:
    """Validated fitness per run, mean best so far and mean tree size, arm by arm."""
    figure = Figure(figsize=(12, 3.8), dpi=80)
    FigureCanvasAgg(figure)
    left, middle, right = figure.subplots(1, 3)
    for k, arm in enumerate(arms):
        values = [r.judged[study.judged_on] for r in arm.runs]
        left.scatter([k] * len(values), values, alpha=0.7)
        left.hlines(statistics.fmean(values), k - 0.25, k + 0.25, color="black")
        curves = [_column(r.path, "best_so_far") for r in arm.runs]
        middle.plot(np.mean(curves, axis=0), label=arm.arm.name)
        sizes = [trailing_mean(_column(r.path, "size"), _window(arms)) for r in arm.runs]
        right.plot(np.mean(sizes, axis=0), label=arm.arm.name)
    left.set_xticks(range(len(arms)), [a.arm.name for a in arms])
    left.set_title(f"validated fitness, {study.judged_on} (bar: mean)", fontsize="medium")
    middle.set_yscale("log")
    trials = arms[0].runs[0].summary["trials"]
    middle.set_title(f"best so far ({trials} trials), mean of runs", fontsize="medium")
    right.set_title(f"tree size, mean of last {_window(arms)} evaluations", fontsize="medium")
    for axes in (middle, right):
        axes.set_xlabel("evaluation")
        axes.legend(fontsize="small")
    for axes in (left, middle, right):
        axes.grid(alpha=0.3)
    figure.tight_layout()
    return png_bytes(figure)


def _column(run: Path, name: str) -> np.ndarray:
    return np.array([float(r[name]) for r in _read_csv(run / "evolution.csv")])


def _window(arms: list[ArmResult]) -> int:
    """The default arm's population: the window of the size means."""
    return int(arms[0].runs[0].summary["population"])


def _mean_std(cell: dict) -> str:
    return f"{_n(float(cell['mean']))} ({_n(float(cell['std']))})"


def _read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _n(value: float) -> str:
    return f"{value:,.0f}" if abs(value) >= 100 else f"{value:.2f}"


def _p(p: float | None) -> str:
    if p is None:
        return "–"  # too few pairs to test
    return "< 0.0001" if p < 0.0001 else f"{p:.4f}"
