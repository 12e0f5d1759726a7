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
