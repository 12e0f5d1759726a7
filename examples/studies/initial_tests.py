"""The thesis's initial tests 1–4 replayed: docs/experiments/initial-tests.md (run_study.py
initial-tests calls this).

1. Each test is a ``gp multirun`` of its preset (``thesis-test1`` … ``thesis-test4``) in
   ROOT/initial-tests/thesis-testN; a finished one is reused, an interrupted one resumed.
2. Each run's best is flown again on its 100 validation trials in its own test's world
   (its crashes by cause and their mean time: does test 3's best dive into the ground?),
   and on the same seeds in the final model's world (equations 25–26, a solid ground, the
   turn limits) — the one yardstick on which bests evolved under different fitness
   functions compare.
3. The best run's best flight of each test is drawn (``simulate --render``, its best seed).
4. The page's generated part is rewritten, the text outside the markers kept.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

from gp.simulate_command import split_settings
from primitives.atomic_write import write_atomically

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
BEGIN, END = "<!-- begin generated: run_study.py initial-tests -->", "<!-- end generated -->"
NAME = "initial-tests"
# --smoke: every test shrunk to seconds (its numbers mean nothing), to try the script
SMOKE = ("--population", "6", "--evaluations", "12", "--set", "time=8",
         "--set", "validation_trials=3")  # fmt: skip


@dataclass(frozen=True)
class Test:
    number: int
    thesis_best: float  # the thesis's best-of-run fitness (Tables 6–8 and the text)
    thesis_evaluation: int  # the evaluation that found it
    lesson: str  # what the thesis says the test taught

    @property
    def preset(self) -> str:
        return f"thesis-test{self.number}"


TESTS = (
    Test(1, 11_544.575, 4_884, "a tight ball that circled; vehicles flew through the ground "
         "and turned at sharp angles; one evaluation per individual was luck"),
    Test(2, 18_030.90, 1_492, "averaged over 3 trials"),
    Test(3, 12_446.42, 1_322, "a solid ground, and under equation 31 'Immediately after "
         "initialization, the swarm would turn and crash into the ground!'"),
    Test(4, 17_435.65, 1_399, "equations 25–26: a crash weighed by the time it leaves"),
)  # fmt: skip


@dataclass
class Run:
    test: Test
    index: int
    path: Path
    summary: dict
    own: dict  # simulate's JSON of the best on its validation trials, in its test's world
    yardstick: dict  # the same trials in the final model's world (no settings)


def run(runs: int, workers: int, root: Path, docs: Path, smoke: tuple[str, ...]) -> None:
    """Make (or reuse) every test's runs, fly their bests and write the page; ``smoke``:
    gp multirun options that shrink every run (to try the script)."""
    started = time.monotonic()
    made = []
    for test in TESTS:
        folder = root / NAME / test.preset
        seconds = _multirun(test, runs, workers, folder, smoke)
        made.append(f"{test.preset} {seconds / 60:.1f} min")
    results = [_judge(t, i, root / NAME / t.preset / f"run-{i:03d}") for t in TESTS
               for i in range(runs)]  # fmt: skip
    pictures = docs / NAME
    pictures.mkdir(parents=True, exist_ok=True)
    for test in TESTS:
        best = min((r for r in results if r.test is test), key=_validated)
        _render(best, pictures / f"{test.preset}.png")
    _write_page(docs / f"{NAME}.md", results, runs, smoke)
    print(f"{NAME}: {', '.join(made)}; this call {(time.monotonic() - started) / 60:.1f} min; "
          f"{docs / NAME}.md", file=sys.stderr)  # fmt: skip


def _multirun(test: Test, runs: int, workers: int, folder: Path, smoke: tuple[str, ...]) -> float:
    timing = folder / "study-time.json"
    if timing.is_file():
        return float(json.loads(timing.read_text())["seconds"])
    started = time.monotonic()
    if (folder / "multirun.json").is_file():
        _run(["gp", "multirun", "--resume", str(folder), "--workers", str(workers)])
    else:
        _run(["gp", "multirun", "--runs", str(runs), "--preset", test.preset, *smoke,
              "--workers", str(workers), "--out", str(folder)])  # fmt: skip
    seconds = time.monotonic() - started
    write_atomically(timing, json.dumps({"seconds": seconds}) + "\n")
    return seconds


def _judge(test: Test, index: int, path: Path) -> Run:
    summary = json.loads((path / "summary.json").read_text())
    own_settings = split_settings(tomllib.loads((path / "params.toml").read_text())[
        "simulate_settings"])  # fmt: skip
    own = _fly(path, summary, "own", own_settings)
    return Run(test, index, path, summary, own, _fly(path, summary, "yardstick", ()))


def _fly(path: Path, summary: dict, name: str, settings: tuple[str, ...]) -> dict:
    """simulate's JSON of the run's best on its validation trials, cached in the run."""
    cached = path / f"initial-tests-{name}.json"
    if not cached.is_file():
        _run(["simulate", *_flight(path, summary, settings), "--trials",
              str(summary["validation_trials"]), "--seed", str(summary["validation_seed"]),
              "--json", "--out", str(cached)], quiet=True)  # fmt: skip
    return json.loads(cached.read_text())


def _flight(path: Path, summary: dict, settings: tuple[str, ...]) -> list[str]:
    args = [str(path / "best.py"), "--map", summary["map"], "--vehicles",
            str(summary["vehicles"]), "--time", repr(summary["time"])]  # fmt: skip
    return args + [word for s in settings for word in ("--set", s)]


def _render(best: Run, picture: Path) -> None:
    settings = split_settings(tomllib.loads((best.path / "params.toml").read_text())[
        "simulate_settings"])  # fmt: skip
    _run(["simulate", *_flight(best.path, best.summary, settings), "--trials", "1", "--seed",
          str(best.summary["best_seed"]), "--render", str(picture)], quiet=True)  # fmt: skip


def _validated(r: Run) -> tuple[float, int]:
    return (r.own["fitness"], r.index)


def _mean(values: list[float]) -> float:
    return statistics.fmean(values) if values else float("nan")


def _time(values: list[float]) -> str:
    """The mean of the runs' mean crash times, "–" where no best crashed at all."""
    known = [v for v in values if v == v]
    return f"{statistics.fmean(known):.1f}" if known else "–"


def _crashes(record: dict) -> tuple[float, float, float]:
    """Per trial: crashes, ground crashes, and their mean time over the trials with any."""
    trials = record["trials"]
    times = [t["mean_crash_time"] for t in trials if t["mean_crash_time"] is not None]
    crashes = _mean([t["crashes"] for t in trials])
    return crashes, _mean([t["crashes_ground"] for t in trials]), _mean(times)


def _write_page(path: Path, results: list[Run], runs: int, smoke: tuple[str, ...]) -> None:
    block = "\n".join([BEGIN, "", *_sections(results, runs, smoke), END])
    text = path.read_text() if path.is_file() else f"# Initial tests\n\n{BEGIN}\n{END}\n"
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    write_atomically(path, head + block + tail)


def _sections(results: list[Run], runs: int, smoke: tuple[str, ...]) -> list[str]:
    first = results[0].summary
    seeds = sorted({r.summary["seed"] for r in results})
    lines = ["## What was run", ""]
    lines += [f"Each test is `gp multirun --runs {runs} --preset thesis-testN"
              f"{' ' + ' '.join(smoke) if smoke else ''}` (seeds {seeds[0]}–{seeds[-1]}); "
              f"each run's best is flown again on its {first['validation_trials']} validation "
              "trials, in its own test's world and in the final model's (equations 25–26, a "
              "solid ground, the turn limits: the yardstick), the same seeds for both.",
              ""]  # fmt: skip
    lines += ["## Best of run against the thesis's", ""]
    lines += [
        "Fitness figures of different fitness functions are not comparable: tests 1–3 "
        "are scored by equation 31, test 4 by equations 25–26; and test 1 flies one trial "
        "an evaluation, so its best is the luckiest of 5,500 single trials.",
        "",
    ]
    lines += ["| test | fitness | thesis: best (evaluation) | ours: best of each run (evaluation) "
              "| ours: validated, mean of the runs | yardstick, mean of the runs |",
              "|---|---|---|---|---|---|"]  # fmt: skip
    for test in TESTS:
        mine = [r for r in results if r.test is test]
        bests = ", ".join(f"{r.summary['best_fitness']:,.0f} ({r.summary['best_evaluation']:,})"
                          for r in mine)  # fmt: skip
        rule = "eq. 25–26" if test.number == 4 else "eq. 31"
        lines.append(
            f"| {test.number} | {rule} | {test.thesis_best:,.2f} ({test.thesis_evaluation:,}) | "
            f"{bests} | {_mean([r.own['fitness'] for r in mine]):,.0f} | "
            f"{_mean([r.yardstick['fitness'] for r in mine]):,.0f} |"
        )
    lines += ["", "## How the bests fly", ""]
    lines += [
        "Per validation trial, mean over the runs' bests; in its own test's world (for "
        "tests 1–2 the ground is no obstacle, so no crash can be the ground's).",
        "",
    ]
    lines += ["| test | crashes | on the ground | mean crash time | targets reached | "
              "crashes under the yardstick |", "|---|---|---|---|---|---|"]  # fmt: skip
    for test in TESTS:
        mine = [r for r in results if r.test is test]
        own = [_crashes(r.own) for r in mine]
        reached = _mean([_mean([t["targets_reached"] for t in r.own["trials"]]) for r in mine])
        yard = _mean([_crashes(r.yardstick)[0] for r in mine])
        lines.append(
            f"| {test.number} | {_mean([c[0] for c in own]):.1f} | "
            f"{_mean([c[1] for c in own]):.1f} | {_time([c[2] for c in own])} | "
            f"{reached:.1f} | {yard:.1f} |"
        )
    lines += ["", "## Each test's best flight", ""]
    for test in TESTS:
        best = min((r for r in results if r.test is test), key=_validated)
        s = best.summary
        lines += [f"**Test {test.number}** ({test.lesson}): run {best.index}'s best, fitness "
                  f"{s['best_fitness']:,.0f} at evaluation {s['best_evaluation']:,} (depth "
                  f"{s['best_depth']}, size {s['best_size']}), its best seed {s['best_seed']}:",
                  "", f"`{s['best_sexpr']}`", "",
                  f"![test {test.number}]({NAME}/{test.preset}.png)", ""]  # fmt: skip
    return lines


def _run(command: list[str], quiet: bool = False) -> None:
    print("$ " + " ".join(command), file=sys.stderr)
    output = subprocess.DEVNULL if quiet else None
    subprocess.run([str(BIN / command[0]), *command[1:]], check=True, cwd=ROOT, stdout=output)
