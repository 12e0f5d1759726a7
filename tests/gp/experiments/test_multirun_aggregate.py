"""The aggregate of made-up runs: runs.csv, aggregate.json, report.md and the best copied."""

import csv
import json
import statistics

import pytest

from gp.experiments.multirun_aggregate import aggregate
from gp.experiments.multirun_plan import plan_runs

FITNESSES = [[90.0, 50.0, 50.0, 20.0], [80.0, 80.0, 30.0, 10.0], [70.0, 60.0, 40.0, 40.0]]


def make_run(run, best_curve):
    run.path.mkdir(parents=True)
    with open(run.path / "evolution.csv", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["evaluation", "fitness", "best_so_far"])
        writer.writerows([i, f, f] for i, f in enumerate(best_curve))
    summary = {"best_fitness": best_curve[-1], "best_evaluation": 3, "best_depth": 4}
    summary |= {"best_size": 9, "evaluations": 4, "failures": 1, "wall_seconds": 1.5}
    (run.path / "summary.json").write_text(json.dumps(summary))
    (run.path / "best.sexpr").write_text(f"(run {run.index})\n")
    (run.path / "best.py").write_text(f"RUN = {run.index}\n")


@pytest.fixture
def made_up(tmp_path):
    runs = plan_runs(tmp_path, 7, 3)
    for run, curve in zip(runs, FITNESSES, strict=True):
        make_run(run, curve)
    return tmp_path, runs


def test_aggregate_of_made_up_runs(made_up):
    multidir, runs = made_up
    result = aggregate(multidir, runs)
    bests = [curve[-1] for curve in FITNESSES]  # 20, 10, 40
    spread = result["best_of_run_fitness"]
    assert spread["mean"] == pytest.approx(statistics.fmean(bests))
    assert spread["std"] == pytest.approx(statistics.stdev(bests))
    assert (spread["min"], spread["max"], spread["median"]) == (10.0, 40.0, 20.0)
    assert (result["best_run"]["run"], result["best_run"]["seed"]) == (1, 8)
    assert (multidir / "best.sexpr").read_text() == "(run 1)\n"
    assert (multidir / "best.py").read_text() == "RUN = 1\n"
    assert (multidir / "progress.png").read_bytes()[:4] == b"\x89PNG"
    assert (result["evaluations"], result["failures"]) == (12, 3)


def test_runs_csv_has_a_row_per_run_from_its_summary(made_up):
    multidir, runs = made_up
    aggregate(multidir, runs)
    with open(multidir / "runs.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["run"], r["seed"], r["directory"]) for r in rows] == [
        ("0", "7", "run-000"),
        ("1", "8", "run-001"),
        ("2", "9", "run-002"),
    ]
    assert [float(r["best_fitness"]) for r in rows] == [20.0, 10.0, 40.0]
    report = (multidir / "report.md").read_text()
    assert "| 23.33 | 15.28 | 20.00 | 10.00 | 40.00 |" in report  # mean, sample std, ...


def test_runs_csv_and_report_carry_each_runs_validated_fitness(made_up):
    multidir, runs = made_up
    summary = json.loads((runs[0].path / "summary.json").read_text())
    (runs[0].path / "summary.json").write_text(json.dumps(summary | {"validated_fitness": 33.5}))
    aggregate(multidir, runs)
    with open(multidir / "runs.csv", newline="") as handle:
        validated = [r["validated_fitness"] for r in csv.DictReader(handle)]
    assert validated == ["33.5", "", ""]  # runs 1 and 2 were not validated
    report = (multidir / "report.md").read_text()
    assert "| 0 | 7 | 20.00 | 33.50 | 3 | 4 | 9 |" in report
    assert "| 1 | 8 | 10.00 | — | 3 | 4 | 9 |" in report


# --- issue 33: a run is judged by its champion when every run has one

IN_RUN = [20.0, 10.0, 40.0]  # the made-up runs' best_fitness: run 1 luckiest in the run
VALIDATED = [35.0, 45.0, 30.0]  # on fresh trials run 2's best flies best
CHAMPIONS = [25.0, 44.0, 28.0]  # and run 0's champion best of all


def give(runs, fields):
    """Add ``fields`` (run index → its summary fields) to the runs' summary.json, and the
    champion's files to every run given a champion_fitness."""
    for index, more in fields.items():
        path = runs[index].path / "summary.json"
        path.write_text(json.dumps(json.loads(path.read_text()) | more))
        if more.get("champion_fitness") is not None:
            (runs[index].path / "champion.sexpr").write_text(f"(champion {index})\n")
            (runs[index].path / "champion.py").write_text(f"CHAMPION = {index}\n")


def champion(index):
    return {"champion_fitness": CHAMPIONS[index], "champion_size": 5 + index,
            "champion_rank": 1 + index}  # fmt: skip


def validated(index):
    return {"validated_fitness": VALIDATED[index]}


FAILED = {"champion_fitness": None, "champion_failure": "no program of the run flew"}


@pytest.mark.parametrize(
    ("fields", "judge", "figures", "best_run", "best_py", "sentence"),
    [
        ({i: validated(i) | champion(i) for i in range(3)}, "champion_fitness", CHAMPIONS, 0,
         "CHAMPION = 0\n", "Each run is judged by its champion: the best, on fresh trials"),
        ({i: validated(i) | (champion(i) if i else {}) for i in range(3)}, "validated_fitness",
         VALIDATED, 2, "RUN = 2\n", "Each run is judged by its best of run's validated fitness"),
        ({i: validated(i) | (champion(i) if i else FAILED) for i in range(3)},
         "validated_fitness", VALIDATED, 2, "RUN = 2\n", "(not every run has a champion)"),
        ({i: champion(i) for i in range(3) if i != 1}, "best_fitness", IN_RUN, 1,
         "RUN = 1\n", "Each run is judged by its best of run's in-run fitness"),
        ({}, "best_fitness", IN_RUN, 1, "RUN = 1\n", "the lowest of the run's noisy evaluations"),
    ],
)  # fmt: skip
def test_runs_are_judged_by_the_first_figure_every_run_has(
    made_up, fields, judge, figures, best_run, best_py, sentence
):
    multidir, runs = made_up
    give(runs, fields)
    result = aggregate(multidir, runs)
    assert result["judged_by"] == judge
    judged = result["judged_fitness"]
    assert judged["mean"] == pytest.approx(statistics.fmean(figures))
    assert judged["std"] == pytest.approx(statistics.stdev(figures))
    assert (judged["min"], judged["max"]) == (min(figures), max(figures))
    assert result["best_of_run_fitness"]["min"] == 10.0  # the in-run figure, as before
    assert result["best_run"]["run"] == best_run
    assert (multidir / "best.py").read_text() == best_py
    report = (multidir / "report.md").read_text()
    assert sentence in report
    assert json.loads((multidir / "aggregate.json").read_text())["judged_by"] == judge


def test_judged_by_champions_the_best_of_all_is_the_best_runs_champion(made_up):
    multidir, runs = made_up
    give(runs, {i: validated(i) | champion(i) for i in range(3)})
    result = aggregate(multidir, runs)
    assert (result["best_run"]["run"], result["best_run"]["champion_fitness"]) == (0, 25.0)
    assert (multidir / "best.sexpr").read_text() == "(champion 0)\n"
    assert (multidir / "champion.sexpr").read_text() == "(champion 0)\n"
    assert (multidir / "champion.py").read_text() == "CHAMPION = 0\n"
    report = (multidir / "report.md").read_text()
    assert "The runs' champion fitness (sample std, n − 1):" in report
    assert "| 32.33 | 10.21 | 28.00 | 25.00 | 44.00 |" in report  # mean, sample std, ...
    assert (
        "The best of all: run 0 (seed 7), champion fitness 25.00 (rank 1 of the run's best "
        "programs by in-run fitness, size 5); its champion copied as best.sexpr and best.py "
        "(and champion.sexpr, champion.py)."
    ) in report
    header = "| run | seed | best fitness | validated (fresh trials) | found at | depth | size |"
    assert header + " champion (same trials) | rank | champion size |" in report
    assert "| 1 | 8 | 10.00 | 45.00 | 3 | 4 | 9 | 44.00 | 2 | 6 |" in report


def test_runs_csv_carries_each_runs_champion_empty_where_it_has_none(made_up):
    multidir, runs = made_up
    give(runs, {0: champion(0), 2: FAILED})
    aggregate(multidir, runs)
    with open(multidir / "runs.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["champion_fitness"], r["champion_size"], r["champion_rank"]) for r in rows] == [
        ("25.0", "5", "1"),
        ("", "", ""),
        ("", "", ""),
    ]
    report = (multidir / "report.md").read_text()
    assert "Run 2's champion could not be flown: no program of the run flew\n" in report
    assert "| 2 | 9 | 40.00 | — | 3 | 4 | 9 | — | — | — |" in report


def test_runs_without_champions_keep_the_old_table(made_up):
    multidir, runs = made_up
    aggregate(multidir, runs)
    report = (multidir / "report.md").read_text()
    assert "| 0 | 7 | 20.00 | — | 3 | 4 | 9 |\n" in report
    assert "champion (same trials)" not in report and "could not be flown" not in report
    assert (
        "The best of all: run 1 (seed 8), best-of-run fitness 10.00 (found at evaluation 3); "
        "copied as best.sexpr and best.py."
    ) in report


def test_a_champion_copied_before_goes_when_the_runs_are_no_longer_judged_by_champions(
    made_up,
):
    multidir, runs = made_up
    give(runs, {i: champion(i) for i in range(3)})
    aggregate(multidir, runs)
    assert (multidir / "champion.py").read_text() == "CHAMPION = 0\n"
    summary = json.loads((runs[0].path / "summary.json").read_text())
    del summary["champion_fitness"]  # as if run 0 were redone without a champion
    (runs[0].path / "summary.json").write_text(json.dumps(summary))
    result = aggregate(multidir, runs)
    assert (result["judged_by"], result["best_run"]["run"]) == ("best_fitness", 1)
    assert (multidir / "best.py").read_text() == "RUN = 1\n"
    assert not (multidir / "champion.py").exists() and not (multidir / "champion.sexpr").exists()
