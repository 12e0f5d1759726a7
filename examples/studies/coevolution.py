"""Issue 35's coevolution study: docs/experiments/coevolution.md.

    .venv/bin/python examples/studies/coevolution.py [--root DIR] [--runs N] [--page-only]

1. RUNS coevolution runs, ``gp coevolve --preset coevo-quick`` with seeds 4357 + r, in
   ROOT/run-SEED (a finished one reused, an interrupted one resumed).
2. Each run's two champions fly 100 trials from seed 0 on the guard map (roles 10/10, the
   preset's own settings): against each other, and each against the other team's
   hand-coded controller (``handcoded-guard``); ``handcoded-guard`` against itself too.
   The flights are kept in ROOT/run-SEED/judged.json; the modules flown, in
   ROOT/judged/run-SEED/ (the run directory is left as gp coevolve wrote it): the
   champion converted, and each team beside the hand-coded other team, composed by
   gp.experiments.teams as ``gp compare --opponent handcoded-guard`` composes them.
3. Each team's figure is its mean fitness over the 100 trials (F_A for the raiders, F_B for
   the guards: docs/model.md §7). The hand-coded reading is one figure (the same trials in
   every run), so each evolved team is tested against it by the one-sample Wilcoxon
   signed-rank test over the runs, Holm over the two teams.
4. Progress or cycling: each run's CIAO curves (ciao.csv); a side progresses in a run when
   its last generation's champion does better against its ancestors than its first does.
5. The page's generated part is rewritten between its markers (the text outside is kept).
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import subprocess
import sys
from pathlib import Path

from gp.experiments.effects import holm
from gp.experiments.stats import detectable_pairs, sign_test_p, wilcoxon_signed_rank
from gp.experiments.teams import judged_against, write_teams
from primitives.atomic_write import write_atomically

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
NAME = "coevolution"
BEGIN, END = "<!-- begin generated: coevolution.py -->", "<!-- end generated -->"
SEED, TRIALS = 4357, 100
PRESET = "coevo-quick"
SIDES = ("raiders", "guards")
FLY = ["--map", "guard", "--set", "roles=10,10", "--trials", str(TRIALS), "--seed", "0"]


def make(root: Path, seed: int) -> Path:
    out = root / f"run-{seed}"
    if (out / "summary.json").is_file():
        return out
    how = ["--resume", str(out)] if out.is_dir() else ["--preset", PRESET, "--seed", str(seed),
                                                        "--out", str(out)]  # fmt: skip
    subprocess.run([BIN / "gp", "coevolve", *how, "--quiet"], check=True)
    return out


def judged(run: Path) -> dict[str, dict[str, float]]:
    """Each pairing's mean fitness of each team over the trials (kept in judged.json)."""
    cached = run / "judged.json"
    if cached.is_file():
        return json.loads(cached.read_text())
    modules = run.parent / "judged" / run.name
    modules.mkdir(parents=True, exist_ok=True)
    champion = modules / "champion.py"
    subprocess.run([BIN / "convert", str(run / "champion.sexpr"), "-o", str(champion)],
                   check=True)  # fmt: skip
    pairings = {"evolved-vs-evolved": champion}
    for role, side in enumerate(SIDES):
        module = modules / f"evolved-{side}-vs-handcoded.py"
        what = f"{side}: {run.name}'s champion; the other team: handcoded-guard's"
        write_teams(module, judged_against(role, champion.name, "handcoded-guard"), what)
        pairings[f"evolved-{side}-vs-handcoded"] = module
    figures = {name: fly(str(module)) for name, module in pairings.items()}
    write_atomically(cached, json.dumps(figures, indent=2) + "\n")
    return figures


def fly(controller: str) -> dict[str, float]:
    done = subprocess.run([BIN / "simulate", controller, *FLY, "--json"], check=True,
                          capture_output=True, text=True)  # fmt: skip
    trials = json.loads(done.stdout)["trials"]
    figures = {side: statistics.fmean(t["teams"][k]["fitness"] for t in trials)
               for k, side in enumerate(SIDES)}  # fmt: skip
    figures["strikes"] = statistics.fmean(t["strikes"] for t in trials)
    figures["interceptions"] = statistics.fmean(t["interceptions"] for t in trials)
    return figures


def ciao_progress(run: Path) -> dict[str, bool]:
    """Whether each side's last champion beats its ancestors by more than its first."""
    with open(run / "ciao.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    progress = {}
    for side in SIDES:
        curve = [float(r[side]) for r in rows if r[side]]
        progress[side] = bool(curve) and curve[-1] < curve[0]
    return progress


def page(root: Path, runs: list[Path], handcoded: dict[str, float], seconds: list[float]) -> str:
    rows, progress = [], {side: 0 for side in SIDES}
    evolved = {side: [] for side in SIDES}  # each run's champion against the hand-coded
    for run in runs:
        figures, moved = judged(run), ciao_progress(run)
        seed = run.name.removeprefix("run-")
        for side in SIDES:
            evolved[side].append(figures[f"evolved-{side}-vs-handcoded"][side])
            progress[side] += moved[side]
        both = figures["evolved-vs-evolved"]
        rows.append(
            f"| {seed} | {figures['evolved-raiders-vs-handcoded']['raiders']:,.0f} | "
            f"{figures['evolved-guards-vs-handcoded']['guards']:,.0f} | {both['raiders']:,.0f} "
            f"| {both['guards']:,.0f} | {both['strikes']:.1f} | {both['interceptions']:.1f} | "
            f"{'yes' if moved['raiders'] else 'no'} | {'yes' if moved['guards'] else 'no'} |"
        )
    n = len(runs)
    tests = {side: wilcoxon_signed_rank(evolved[side], [handcoded[side]] * n).p for side in SIDES}
    adjusted = dict(zip(SIDES, holm([tests[s] for s in SIDES]), strict=True))
    lines = [BEGIN, "", f"n = {n} runs of `gp coevolve --preset {PRESET}`, seeds {SEED}–"
             f"{SEED + n - 1} (median {statistics.median(seconds):.0f} s a run on the project's "
             f"2-core machine); every flight {TRIALS} trials from seed 0 on `guard`, roles 10/10.",
             "", f"`handcoded-guard` against itself: raiders {handcoded['raiders']:,.0f}, guards "
             f"{handcoded['guards']:,.0f}, strikes {handcoded['strikes']:.1f}, interceptions "
             f"{handcoded['interceptions']:.1f} a trial.", "",
             "| seed | evolved raiders vs hand-coded guards (F_A) | evolved guards vs hand-coded "
             "raiders (F_B) | champions: raiders' F_A | champions: guards' F_B | strikes | "
             "interceptions | CIAO progress, raiders | CIAO progress, guards |",
             "|---|---|---|---|---|---|---|---|---|", *rows, "",
             "**Each evolved team against the hand-coded one** (the one-sample Wilcoxon "
             "signed-rank test of the runs' figures against the hand-coded team's, two-sided, "
             "Holm over the two teams; the design needs "
             f"{detectable_pairs(n, 2) or '–'} of {n} runs on one side):", "",
             "| team | median evolved | hand-coded | runs better | Wilcoxon p | Holm p |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for side in SIDES:
        better = sum(v < handcoded[side] for v in evolved[side])
        lines.append(f"| {side} | {statistics.median(evolved[side]):,.0f} | "
                     f"{handcoded[side]:,.0f} | {better} of {n} | {tests[side]:.3g} | "
                     f"{adjusted[side]:.3g} |")  # fmt: skip
    lines += ["", "**CIAO progress** (a side's last champion better against its ancestors "
              "than its first): " + ", ".join(
                  f"{side} {progress[side]} of {n} (sign test p "
                  f"{sign_test_p(progress[side], n):.3g})" for side in SIDES) + ".", "",
              END]  # fmt: skip
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT / "runs" / "studies" / NAME)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--page-only", action="store_true", help="make no run")
    args = parser.parse_args()
    seeds = [SEED + r for r in range(args.runs)]
    runs = (
        [args.root / f"run-{s}" for s in seeds if (args.root / f"run-{s}/summary.json").is_file()]
        if args.page_only
        else [make(args.root, s) for s in seeds]
    )
    cached = args.root / "handcoded.json"
    if not cached.is_file():
        write_atomically(cached, json.dumps(fly("handcoded-guard")) + "\n")
    handcoded = json.loads(cached.read_text())
    seconds = [json.loads((r / "summary.json").read_text())["seconds"]["elapsed"] for r in runs]
    doc = ROOT / "docs" / "experiments" / f"{NAME}.md"
    text = doc.read_text() if doc.is_file() else f"# Coevolution\n\n{BEGIN}\n{END}\n"
    start, end = text.index(BEGIN), text.index(END) + len(END)
    write_atomically(doc, text[:start] + page(args.root, runs, handcoded, seconds) + text[end:])
    print(f"{NAME}: {len(runs)} runs; {doc}")


if __name__ == "__main__":
    main()
