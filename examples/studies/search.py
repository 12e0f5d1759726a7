"""Issue 33's search study: docs/experiments/search.md.

    .venv/bin/python examples/studies/search.py                  # every arm, then the page
    .venv/bin/python examples/studies/search.py --root DIR       # runs kept elsewhere
    .venv/bin/python examples/studies/search.py --page-only      # the page from what is there

1. Each arm is a ``gp multirun`` at the thesis's size (350 × 2,100 × 5 trials, T0,
   baseline) from seed 4357, in ROOT/ARM; a finished one is reused, an interrupted one
   resumed (runs are functions of their parameters and seeds), and one with fewer runs
   than planned extended by a part of the next seeds (ROOT/ARM-b, ARM-c, …). ``--page-only``
   makes no run: an arm with fewer finished runs than planned is reported at the n it
   has.
2. Each run's best of run (best.py) and champion (champion.py) fly the study's 100 trials
   (baseline, 20 vehicles, seeds 0–99: set C, which chose nothing), and so do the literal
   ``handcoded`` at maximum speed 1.0 (the thesis's protocol) and 2.0; the flights are
   kept in ROOT/ARM/judged.json.
3. Arms share seeds (run r of every arm has seed 4357 + r and the same initial population),
   so each arm is compared with thesis-test5 paired by seed: the Wilcoxon signed-rank test
   of the run's figure on set C, Holm over the arms, the paired A12 and the smallest
   effect the design could detect.
4. The page's generated part is rewritten between its markers (the text outside is kept),
   with its tables as CSV and its charts in docs/experiments/search/.
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from gp.experiments.paired import paired_against
from gp.experiments.stats import beats
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text
from primitives.png import png_bytes

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
NAME = "search"
BEGIN, END = "<!-- begin generated: search.py -->", "<!-- end generated -->"
SEED = 4357
TRIALS = 100  # set C: seeds 0 .. 99, as the other studies' comparisons
WORSE_THAN = 94_000.0  # the thesis's own test-5 controller in our world (issue 33)
FULL = ["--population", "350", "--evaluations", "2100", "--trials", "5"]


@dataclass(frozen=True)
class Arm:
    name: str
    label: str
    options: tuple[str, ...]
    runs: int
    judged_by: str = "champion"  # "champion", or "best" (the best of run)


# every arm chooses its champion on 50 trials (the search preset's; the default is 20)
T5 = ("--preset", "thesis-test5", "--set", "champion_trials=50")
ARMS = (
    Arm("test5-best", "thesis-test5 as it is (best of run)", T5, 20, "best"),
    Arm("test5", "thesis-test5 + champion", T5, 20),
    Arm("memory", "+ program memory", (*T5, "--set", "program_memory=true"), 20),
    Arm("retries", "+ clone retries 100", (*T5, "--set", "clone_retries=100"), 20),
    Arm(
        "mutation",
        "+ mutation 0.1",
        (*T5, "--set", "mutation_prob=0.1", "--set", "crossover_prob=0.8"),
        20,
    ),  # fmt: skip
    Arm("tworst", "+ tournament-worst", (*T5, "--set", "replacement=tournament-worst"), 20),
    Arm("search", "the search preset", ("--preset", "search"), 20),
    Arm(
        "search10x",
        "search, 10× the evaluations",
        ("--preset", "search", "--evaluations", "21000"),
        10,
    ),  # fmt: skip
)
REFERENCE = "test5-best"  # what every arm is paired with: the thesis's result as it is
OPTIONS_REFERENCE = "test5"  # and each option arm with: the thesis's engine + the champion


def folder_of(root: Path, arm: Arm) -> Path:
    """The multirun directory: the best-of-run arm judges thesis-test5's own runs."""
    return root / ("test5" if arm.name == "test5-best" else arm.name)


def parts_of(root: Path, arm: Arm) -> list[Path]:
    """The arm's multirun directories: its own, then the parts that extended it to more
    seeds (``NAME-b``, ``NAME-c``, …, each a multirun of the next seeds)."""
    first = folder_of(root, arm)
    return [first, *sorted(p for p in root.glob(f"{first.name}-?") if p.is_dir())]


def make(root: Path, arm: Arm, workers: int) -> None:
    """The arm's runs made, resumed, or extended by a part of the seeds still missing."""
    parts = parts_of(root, arm)
    for part in parts:  # go on with what was stopped, then see what is still missing
        if part.is_dir() and not (part / "aggregate.json").is_file():
            _multirun(["--resume", str(part)], workers)
    runs = finished_runs(root, arm)
    if len(runs) >= arm.runs:
        return
    folder = parts[0] if not parts[0].is_dir() else root / f"{parts[0].name}-{chr(97 + len(parts))}"
    first = max((_seed(r) for r in runs), default=SEED - 1) + 1
    _multirun([*arm.options, "--runs", str(arm.runs - len(runs)), "--seed", str(first), "--out",
               str(folder)], workers)  # fmt: skip


def _multirun(how: list[str], workers: int) -> None:
    subprocess.run([BIN / "gp", "multirun", *how, "--workers", str(workers)], check=True)


def finished_runs(root: Path, arm: Arm) -> list[Path]:
    """The arm's finished runs over all its parts, by seed, at most its planned number."""
    runs = [r for p in parts_of(root, arm) for r in p.glob("run-*")]
    return sorted((r for r in runs if (r / "summary.json").is_file()), key=_seed)[: arm.runs]


def _seed(run: Path) -> int:
    return int(json.loads((run / "summary.json").read_text())["seed"])


def fly(controller: str | Path, max_speed: float | None = None) -> list[float]:
    """The fitness of each of set C's trials."""
    speed = ["--max-speed", str(max_speed)] if max_speed else []
    done = subprocess.run(
        [BIN / "simulate", str(controller), "--map", "baseline", "--vehicles", "20",
         "--trials", str(TRIALS), "--seed", "0", "--json", *speed],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    return [float(t["fitness"]) for t in json.loads(done.stdout)["trials"]]


def judged(run: Path) -> dict[str, list[float]]:
    """The run's best of run and champion on set C, flown once and kept beside the run."""
    kept = run / "judged.json"
    if kept.is_file():
        return json.loads(kept.read_text())
    flights = {"best": fly(run / "best.py"), "champion": fly(run / "champion.py")}
    write_atomically(kept, json.dumps(flights))
    return flights


@dataclass
class RunFigures:
    seed: int
    best: float  # the best of run on set C
    champion: float  # the champion on set C
    champion_trials: list[float]
    best_trials: list[float]
    summary: dict
    distinct: list[int]
    best_so_far: list[float]


def figures(run: Path) -> RunFigures:
    summary = json.loads((run / "summary.json").read_text())
    flights = judged(run)
    with open(run / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return RunFigures(
        seed=summary["seed"],
        best=statistics.fmean(flights["best"]),
        champion=statistics.fmean(flights["champion"]),
        champion_trials=flights["champion"],
        best_trials=flights["best"],
        summary=summary,
        distinct=[int(r["distinct"]) for r in rows],
        best_so_far=[float(r["best_so_far"]) for r in rows],
    )


def value(arm: Arm, run: RunFigures) -> float:
    return run.best if arm.judged_by == "best" else run.champion


def trials_of(arm: Arm, run: RunFigures) -> list[float]:
    return run.best_trials if arm.judged_by == "best" else run.champion_trials


def fmt(number: float | None, digits: int = 0) -> str:
    return "–" if number is None else f"{number:,.{digits}f}"


def arm_rows(results: dict[str, list[RunFigures]], hand: dict[str, list[float]]) -> list[dict]:
    rows = []
    for arm in ARMS:
        runs = results.get(arm.name, [])
        if not runs:
            continue
        values = [value(arm, r) for r in runs]
        wins = {speed: sum(beats(trials_of(arm, r), hand[speed]) for r in runs) for speed in hand}
        sizes = [r.summary["champion_size" if arm.judged_by == "champion" else "best_size"]
                 for r in runs]  # fmt: skip
        rows.append({
            "arm": arm.name, "label": arm.label, "judged by": arm.judged_by, "n": len(runs),
            "median": statistics.median(values), "mean": statistics.fmean(values),
            "best": min(values), "worst": max(values),
            f"worse than {WORSE_THAN:,.0f}": sum(v > WORSE_THAN for v in values),
            "beat handcoded 1.0": wins["1.0"], "beat handcoded 2.0": wins["2.0"],
            "median size": statistics.median(sizes),
            "median final distinct": statistics.median(r.distinct[-1] for r in runs),
            "median flights saved": statistics.median(
                r.summary.get("flights_saved", 0) for r in runs),
            "median wall s": statistics.median(r.summary["wall_seconds"] for r in runs),
        })  # fmt: skip
    return rows


def paired_rows(results: dict[str, list[RunFigures]], against: str = REFERENCE) -> list[dict]:
    """Every arm against ``against`` (by default thesis-test5's best of run), paired by
    seed, Holm over the arms; against an arm judged by its champion, only the arms judged
    so (what the option adds beyond the champion)."""
    base = next(a for a in ARMS if a.name == against)
    reference = {r.seed: value(base, r) for r in results.get(against, [])}
    arms = {
        a.name: {r.seed: value(a, r) for r in results[a.name]}
        for a in ARMS
        if a.name not in (against, REFERENCE) and results.get(a.name)
    }
    return [
        {
            "arm": p.arm,
            "n pairs": p.pairs,
            "better in": p.better_in,
            "median difference": p.median_difference,
            "paired A12": p.a12,
            "Wilcoxon p": p.p,
            "detectable": p.detectable,
            "Holm p": p.p_holm,
        }  # fmt: skip
        for p in paired_against(reference, arms)
    ]


def seed_rows(results: dict[str, list[RunFigures]]) -> list[dict]:
    rows = []
    for arm in ARMS:
        if arm.judged_by == "best":
            continue
        for r in results.get(arm.name, []):
            s = r.summary
            rows.append({
                "arm": arm.name, "seed": r.seed, "best of run (in run)": s["best_fitness"],
                "best of run (set C)": r.best, "best size": s["best_size"],
                "champion (set B)": s.get("champion_fitness"), "champion (set C)": r.champion,
                "champion size": s.get("champion_size"), "champion rank": s.get("champion_rank"),
                "champion sexpr": s.get("champion_sexpr"),
                "final distinct": r.distinct[-1],
            })  # fmt: skip
    return rows


def chart(results: dict[str, list[RunFigures]], path: Path) -> None:
    """The median run of each arm (by its figure): best so far and distinct programs."""
    figure = Figure(figsize=(9, 7), dpi=100)
    FigureCanvasAgg(figure)
    top, bottom = figure.subplots(2, 1, sharex=True)
    for arm in ARMS:
        runs = sorted(results.get(arm.name, []), key=lambda r: value(arm, r))
        if not runs or arm.judged_by == "best" or arm.name == "search10x":
            continue
        median = runs[(len(runs) - 1) // 2]
        x = np.arange(len(median.best_so_far))
        top.plot(x, median.best_so_far, label=f"{arm.name} (seed {median.seed})", linewidth=1)
        bottom.plot(x, median.distinct, linewidth=1)
    top.set_yscale("log")
    top.set_ylabel("best so far (in run)")
    bottom.set_ylabel("distinct programs")
    bottom.set_xlabel("evaluation")
    top.legend(fontsize=7)
    top.set_title("each arm's median run (by its judged figure on set C)")
    figure.tight_layout()
    write_atomically(path, png_bytes(figure))


def table(rows: list[dict], digits: dict[str, int] | None = None) -> str:
    if not rows:
        return "(no runs yet)\n"
    names = list(rows[0])
    lines = ["| " + " | ".join(names) + " |", "|" + "---|" * len(names)]
    for row in rows:
        cells = []
        for name in names:
            cell = row[name]
            if cell is None:
                cell = "–"  # not tested, or not there
            elif isinstance(cell, float):
                cell = f"{cell:.3g}" if abs(cell) < 10 else fmt(cell, (digits or {}).get(name, 0))
            cells.append(str(cell))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_csv(path: Path, rows: list[dict]) -> None:
    if rows:
        write_atomically(path, csv_text(list(rows[0]), rows))


def page(results: dict[str, list[RunFigures]], hand: dict[str, list[float]], docs: Path) -> None:
    folder = docs / NAME
    folder.mkdir(parents=True, exist_ok=True)
    arms, paired, seeds = arm_rows(results, hand), paired_rows(results), seed_rows(results)
    options = paired_rows(results, OPTIONS_REFERENCE)
    tables = (("arms", arms), ("paired", paired), ("paired-options", options), ("runs", seeds))
    for name, rows in tables:
        write_csv(folder / f"{name}.csv", rows)
    chart(results, folder / "median-runs.png")
    hand_line = ", ".join(
        f"at {speed}: mean {statistics.fmean(v):,.0f}, std {statistics.stdev(v):,.0f}"
        for speed, v in hand.items()
    )
    generated = "\n".join([
        BEGIN,
        "",
        f"Set C: baseline, 20 vehicles, {TRIALS} trials from seed 0. The literal `handcoded` "
        f"on set C {hand_line}.",
        "",
        "**Arms** (each run judged on set C by its champion, or by its best of run where "
        "the row says so; \"beat handcoded\": lower mean and Welch p < 0.05 on the 100 "
        "trials):",
        "",
        table(arms),
        f"**Paired by seed with `{REFERENCE}`** (thesis-test5's best of run on set C, the "
        "same seeds): Wilcoxon signed-rank, two-sided, Holm over the arms below; paired A12 "
        "is the share of seeds where the arm's figure is the higher (below 0.5: the arm "
        "better); \"detectable\": the fewest of the n pairs that must favour one arm for "
        "the exact test to reach p < 0.05 after Holm (its strictest step); an arm of fewer "
        "than 6 seeds cannot reach it and is not tested (–), nor counted in Holm's family.",
        "",
        table(paired, {"median difference": 0}),
        f"**Paired by seed with `{OPTIONS_REFERENCE}`** (thesis-test5's champion on set C): "
        "what each option adds beyond the champion; the same test, Holm over these arms "
        "([paired-options.csv](search/paired-options.csv)):",
        "",
        table(options, {"median difference": 0}),
        "Every run: [runs.csv](search/runs.csv) (champion on set B is its own summary's "
        "figure, on the best of run's validation trials). Each arm's median run:",
        "",
        "![median runs](search/median-runs.png)",
        "",
        END,
    ])  # fmt: skip
    doc = docs / f"{NAME}.md"
    text = doc.read_text() if doc.is_file() else f"# The search\n\n{BEGIN}\n{END}\n"
    before, _, rest = text.partition(BEGIN)
    _, _, after = rest.partition(END)
    write_atomically(doc, before + generated + after)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT / "runs" / "studies" / NAME)
    parser.add_argument("--docs", type=Path, default=ROOT / "docs" / "experiments")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--page-only", action="store_true", help="make no run")
    args = parser.parse_args()
    results: dict[str, list[RunFigures]] = {}
    if not args.page_only:
        for arm in ARMS:
            make(args.root, arm, args.workers)
    found: dict[Path, list[Path]] = {}  # each folder read once: arms of one folder agree
    for arm in ARMS:
        folder = folder_of(args.root, arm)
        if folder not in found:
            found[folder] = finished_runs(args.root, arm)
        runs = found[folder][: arm.runs]
        results[arm.name] = [figures(r) for r in runs]
        print(f"{arm.name}: {len(runs)} runs judged", flush=True)
    hand_file = args.root / "handcoded.json"
    if not hand_file.is_file():
        flights = {"1.0": fly("handcoded", 1.0), "2.0": fly("handcoded", 2.0)}
        write_atomically(hand_file, json.dumps(flights))
    page(results, json.loads(hand_file.read_text()), args.docs)


if __name__ == "__main__":
    main()
