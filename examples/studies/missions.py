"""Issue 21's missions studied: docs/experiments/missions.md (run_study.py missions calls this).

1. Each shipped mission is a ``gp multirun`` of RUNS runs (the studies' scale: quick,
   1000 evaluations) on its map in ROOT/missions/MAP; recon-square's runs use primitive
   set recon (getNearestUnseen for getTargetPosition). A finished one is reused, an
   interrupted one resumed.
2. Each run is judged by its champion (its best of run, for runs made before champions)
   on its 100 validation trials (summary.json).
3. ``gp compare`` flies each mission's best with the hand-coded controllers of that
   mission (handcoded and handcoded-unit, or their -recon readings), at the thesis's
   maximum speed 1.0 and at the simulator's 2.0, 100 trials from seed 0.
4. The same trials of the evolved best and the hand-coded at 2.0 are flown once more by
   ``simulate --json`` for what gp compare does not tabulate: each vehicle's share of time
   within the target radius (tracking) and the coverage curve (recon, drawn).
5. Each mission's best evolved flight is drawn (seed 0), and the page's generated part is
   rewritten, the text outside the markers kept.
"""

from __future__ import annotations

import csv
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

from gp.experiments.stats import beats
from primitives.atomic_write import write_atomically

sys.path.insert(0, str(Path(__file__).resolve().parent))
from studies import judged_fitness, judged_module  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
NAME = "missions"
BEGIN, END = "<!-- begin generated: run_study.py missions -->", "<!-- end generated -->"
MISSIONS = ("tracking-circle", "tracking-figure8", "recon-square", "shifting-goals")
TRIALS, SEED = 100, 0
# --smoke: every run shrunk to seconds (its numbers mean nothing), to try the script
SMOKE = ("--population", "6", "--evaluations", "12", "--trials", "1", "--set",
         "validation_trials=3", "--set", "champion_trials=3")  # fmt: skip
SMOKE_TIME = {"shifting-goals": 101}  # past its last event (the map refuses a flight ending before)


def hand_coded(mission: str) -> tuple[str, str]:
    suffix = "-recon" if mission.startswith("recon") else ""
    return f"handcoded{suffix}", f"handcoded-unit{suffix}"


def run(runs: int, workers: int, root: Path, docs: Path, scale: tuple[str, ...],
        smoke: bool) -> None:  # fmt: skip
    """Make (or reuse) every mission's runs, compare and draw them, and write the page;
    ``scale``: the gp multirun options of every run."""
    started = time.monotonic()
    pictures = docs / NAME
    pictures.mkdir(parents=True, exist_ok=True)
    sections = []
    for mission in MISSIONS:
        folder = root / NAME / mission
        options = [*scale, "--map", mission]
        if mission.startswith("recon"):
            options += ["--set", "primitive_set=recon"]
        if smoke:
            options += [*SMOKE, "--set", f"time={SMOKE_TIME.get(mission, 8)}"]
        _multirun(folder, runs, workers, options)
        bests = [json.loads((folder / f"run-{i:03d}" / "summary.json").read_text())
                 for i in range(runs)]  # fmt: skip
        best = min(range(runs), key=lambda i: (judged_fitness(bests[i]), i))
        best_run = folder / f"run-{best:03d}"
        trials = 3 if smoke else TRIALS
        compared = _compare(mission, best_run, root / f"{NAME}-compare" / mission, workers, trials)
        every = [_fitness(_fly(judged_module(folder / f"run-{i:03d}"), mission, trials,
                               root / NAME / f"{mission}-runs" / f"run-{i:03d}.json"))
                 for i in range(runs)]  # fmt: skip
        flights = {label: _fly(path, mission, trials, root / NAME / f"{mission}-{label}.json")
                   for label, path in (("evolved", judged_module(best_run)),
                                       ("hand-coded", hand_coded(mission)[0]))}  # fmt: skip
        _run(["simulate", str(judged_module(best_run)), "--map", mission, "--trials", "1",
              "--seed", "0", "--render", str(pictures / f"best-{mission}.png")],
             quiet=True)  # fmt: skip
        if mission.startswith("recon"):
            _coverage_chart(flights, pictures / "recon-coverage.png")
        sections += _section(mission, bests, best, compared, flights, options)
        sections += _every_run(
            every, compared["trials"], bests[0].get("champion_fitness") is not None
        )
    _write_page(docs / f"{NAME}.md", runs, scale, sections)
    print(
        f"{NAME}: this call {(time.monotonic() - started) / 60:.1f} min; {docs / NAME}.md",
        file=sys.stderr,
    )


def _multirun(folder: Path, runs: int, workers: int, options: list[str]) -> None:
    if (folder / "study-time.json").is_file():
        return
    started = time.monotonic()
    if (folder / "multirun.json").is_file():
        _run(["gp", "multirun", "--resume", str(folder), "--workers", str(workers)])
    else:
        _run(["gp", "multirun", "--runs", str(runs), *options, "--workers", str(workers),
              "--out", str(folder)])  # fmt: skip
    seconds = time.monotonic() - started
    write_atomically(folder / "study-time.json", json.dumps({"seconds": seconds}) + "\n")


def _compare(mission: str, best: Path, out: Path, workers: int, trials: int) -> dict:
    """gp compare of the evolved best and the mission's hand-coded controllers at 1.0 and
    2.0; its summary and test rows."""
    plain, unit = hand_coded(mission)
    contenders = [(str(best), "evolved", None), (plain, "hand-coded-1.0", 1.0),
                  (unit, "hand-coded-unit-1.0", 1.0), (plain, "hand-coded-2.0", 2.0),
                  (unit, "hand-coded-unit-2.0", 2.0)]  # fmt: skip
    command = ["gp", "compare", *(c for c, _, _ in contenders)]
    for _, label, speed in contenders:
        command += ["--label", label]
        if speed is not None:
            command += ["--max-speed", f"{label}={speed}"]
    command += ["--config", f"{mission}:20", "--trials", str(trials), "--seed", str(SEED),
                "--workers", str(workers), "--out", str(out), "--force"]  # fmt: skip
    if not (out / "ttests.csv").is_file():
        _run(command)
    return {"summary": _rows(out / "summary.csv"), "tests": _rows(out / "ttests.csv"),
            "trials": _rows(out / "trials.csv"), "command": command}  # fmt: skip


def _fly(controller: Path | str, mission: str, trials: int, cached: Path) -> dict:
    if not cached.is_file():
        cached.parent.mkdir(parents=True, exist_ok=True)
        _run(["simulate", str(controller), "--map", mission, "--trials", str(trials),
              "--seed", str(SEED), "--json", "--out", str(cached)], quiet=True)  # fmt: skip
    return json.loads(cached.read_text())


def _fitness(record: dict) -> list[float]:
    return [float(t["fitness"]) for t in record["trials"]]


def _every_run(every: list[list[float]], compared: list[dict], champions: bool) -> list[str]:
    """Every run judged, not only the best: each run's champion (or best) flown on the
    comparison's trials, and how many of them beat each hand-coded reading there."""
    judged = "champion" if champions else "best of run"
    means = [statistics.fmean(trials) for trials in every]
    lines = [f"Every run's {judged} on the same {len(every[0])} trials (seed {SEED}), as run "
             f"0, 1, …: " + ", ".join(f"{m:,.0f}" for m in means)
             + f"; median {statistics.median(means):,.0f}. Runs whose {judged} beats the "
             "hand-coded reading there (a lower mean and Welch p < 0.05 over the trials):",
             ""]  # fmt: skip
    hand = {}
    for row in compared:
        if row["controller"].startswith("hand-coded"):
            hand.setdefault(row["controller"], []).append(float(row["fitness"]))
    beaten = []
    for label, trials in hand.items():
        wins = sum(beats(e, trials) for e in every)
        beaten.append(f"{label} ({statistics.fmean(trials):,.0f}): {wins} of {len(every)}")
    return [*lines, "; ".join(beaten) + ".", ""]


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _coverage_chart(flights: dict, picture: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from primitives.png import png_bytes

    figure = Figure(figsize=(7, 4), dpi=100)
    FigureCanvasAgg(figure)
    axes = figure.subplots()
    for label, record in flights.items():
        curves = [t["coverage_curve"] for t in record["trials"]]
        mean = [statistics.fmean(c[s] for c in curves) for s in range(len(curves[0]))]
        axes.plot(range(1, len(mean) + 1), [100 * m for m in mean], label=label)
    axes.set(xlabel="time", ylabel="cells seen (%), mean of the trials", ylim=(0, 101))
    axes.grid(alpha=0.3)
    axes.legend()
    title = "recon-square: the share of cells seen"
    axes.set_title(title)
    figure.tight_layout()
    write_atomically(picture, png_bytes(figure, title))


def _mean(values: list[float]) -> float:
    return statistics.fmean(values) if values else float("nan")


def _cell(summary: list[dict], label: str, measure: str) -> str:
    row = next(r for r in summary if r["controller"] == label and r["measure"] == measure)
    return f"{float(row['mean']):,.1f}"


def _section(mission: str, bests: list[dict], best: int, compared: dict, flights: dict,
             options: list[str]) -> list[str]:  # fmt: skip
    summary, tests = compared["summary"], compared["tests"]
    labels = list(dict.fromkeys(r["controller"] for r in summary))
    validated = ", ".join(f"{judged_fitness(b):,.0f}" for b in bests)
    judged = "champion" if bests[0].get("champion_fitness") is not None else "best"
    lines = [f"## {mission}", ""]
    lines += [f"`gp multirun {' '.join(options)}`; each run's {judged} validated on its 100 "
              f"fresh trials: {validated} (run {best}'s is compared).", ""]  # fmt: skip
    term = {"recon": ["unseen"], "tracking": ["away"]}.get(mission.split("-")[0], [])
    measures = ["fitness", "crashes", "targets_reached", "center_dist", "target_dist", *term,
                "fuel", "completion_time"]  # fmt: skip
    lines += ["| controller | " + " | ".join(measures) + " |",
              "|---|" + "---|" * len(measures)]  # fmt: skip
    for label in labels:
        lines.append(f"| {label} | " + " | ".join(_cell(summary, label, m) for m in measures)
                     + " |")  # fmt: skip
    lines += [
        "",
        "The evolved best against each hand-coded reading, paired by trial (every controller "
        "flies the same 100 starts): the Wilcoxon signed-rank test, Holm-corrected over the "
        "comparison's pairs of controllers, its verdict, and the paired A12 (the share of "
        "trials where the evolved's value is the higher: below 0.5 the evolved is lower in "
        "most); beside them the unpaired Welch p (uncorrected) and A12 = P(evolved > other):",
        "",
    ]
    lines += [
        "| measure | against | mean evolved | mean other | W p Holm | paired A12 | verdict "
        "| Welch p | A12 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    shown = ("fitness", "crashes", *term, "fuel")
    for r in tests:
        if r["controller_a"] == "evolved" and r["measure"] in shown:
            lines.append(f"| {r['measure']} | {r['controller_b']} | {float(r['mean_a']):,.1f} | "
                         f"{float(r['mean_b']):,.1f} | {float(r['wx_p_holm']):.3g} | "
                         f"{float(r['paired_a12']):.2f} | {r['paired_verdict']} | "
                         f"{float(r['p']):.3g} | {float(r['a12']):.2f} |")  # fmt: skip
    lines.append("")
    if mission.startswith("tracking"):
        shares = {label: [s for t in f["trials"] for s in t["within_target"]]
                  for label, f in flights.items()}  # fmt: skip
        lines += ["Share of the flight each vehicle ended a step within the target radius "
                  "(mean over vehicles and trials): " + ", ".join(
                      f"{label} {100 * _mean(s):.1f} %" for label, s in shares.items())
                  + " (hand-coded at 2.0).", ""]  # fmt: skip
    if mission.startswith("recon"):
        lines += ["Cells seen at the end, mean of the trials: " + ", ".join(
            f"{label} {100 * _mean([t['coverage'] for t in f['trials']]):.1f} % "
            f"(all seen by {_done(f)})" for label, f in flights.items())
            + " (hand-coded at 2.0); the curve:", "",
            f"![coverage]({NAME}/recon-coverage.png)", ""]  # fmt: skip
    lines += [f"![best evolved flight on {mission}]({NAME}/best-{mission}.png)", ""]
    return lines


def _done(record: dict) -> str:
    """The mean completion time, over the trials whose cells were all seen."""
    times = [t["completion_time"] for t in record["trials"] if t["coverage"] == 1.0]
    return f"t = {_mean(times):.1f} in {len(times)} trials" if times else "no trial"


def _write_page(path: Path, runs: int, scale: tuple[str, ...], sections: list[str]) -> None:
    head = ["## What was run", "",
            f"For each shipped mission, `gp multirun --runs {runs} {' '.join(scale)}` on its "
            "map (seeds 4357 on); its best (by the validated fitness) goes into `gp compare` "
            f"with the mission's two hand-coded controllers at maximum speed 1.0 (the thesis's) "
            f"and 2.0, {TRIALS} trials from seed {SEED}. The tables are that comparison's means "
            "per trial.", ""]  # fmt: skip
    block = "\n".join([BEGIN, "", *head, *sections, END])
    text = path.read_text() if path.is_file() else f"# Missions\n\n{BEGIN}\n{END}\n"
    before, _, rest = text.partition(BEGIN)
    _, _, after = rest.partition(END)
    write_atomically(path, before + block + after)


def _run(command: list[str], quiet: bool = False) -> None:
    print("$ " + " ".join(command), file=sys.stderr)
    output = subprocess.DEVNULL if quiet else None
    subprocess.run([str(BIN / command[0]), *command[1:]], check=True, cwd=ROOT, stdout=output)
