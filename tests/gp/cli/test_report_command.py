"""gp report RUN_DIR: a run's state, running, stopped or finished, and its plot redrawn."""

import json
import os

import pytest
from click.testing import CliRunner

from gp.cli import main
from gp.evaluation.programs import command_name
from gp.run.runner import execute, new_run
from tests.gp.fakes import CountingEvaluator, small_params
from tests.gp.plots.handmade import rows, write
from tests.gp.run.test_resume import KilledError, kill_after

GP = command_name("gp")  # as the programs print it (.venv/bin/gp, not activated)


def report(path):
    return CliRunner().invoke(main, ["report", str(path)])


def test_a_finished_run(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    execute(run_dir, params, state, CountingEvaluator(fail_every=10), show_progress=False)
    (run_dir.path / "fitness.png").unlink()
    result = report(run_dir.path)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0] == f"run {run_dir.path}: finished"
    assert lines[1] == "evaluations 80 of 80 (pseudo-generation 4 of 4)"
    assert lines[2].startswith("best fitness ") and ", population mean " in lines[2]
    assert lines[3].startswith("rate ") and " evaluations/s over " in lines[3]
    assert lines[4] == f"failures 8 of 80 (see {run_dir.failures})"
    assert lines[-1] == f"redrew {run_dir.path / 'fitness.png'}"
    assert (run_dir.path / "fitness.png").read_bytes()[:4] == b"\x89PNG"


def test_a_running_run_names_its_process(tmp_path):
    run_dir, _ = new_run(tmp_path / "run", small_params())  # holds the lock, as a run does
    result = report(run_dir.path)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[0] == f"run {run_dir.path}: running (process {os.getpid()})"
    assert "evaluations 0 of 80" in result.stdout
    run_dir.release()


def test_a_stopped_run_says_how_to_go_on(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    kill_after(run_dir, 30)
    with pytest.raises(KilledError):
        execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    result = report(run_dir.path)
    assert result.stdout.splitlines()[0] == (
        f"run {run_dir.path}: stopped; go on with: {GP} evolve --resume {run_dir.path}"
    )
    assert "evaluations 30 of 80 (pseudo-generation 1 of 4)" in result.stdout


def test_what_is_not_a_run_directory_is_refused(tmp_path):
    result = report(tmp_path)
    assert result.exit_code == 1
    assert result.stderr == f"Error: {tmp_path} is not a run directory: it has no params.toml\n"


def _finished(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    return run_dir


VALIDATED = {"validated_fitness": 30.0, "validated_std": 2.0, "validation_trials": 100}
CHAMPION = {"champion_fitness": 25.0, "champion_rank": 3, "champion_candidates": 10,
            "champion_size": 9, "champion_selection_trials": 20}  # fmt: skip
VALIDATED_LINE = "validated on 100 fresh trials: mean 30, std 2"
CHAMPION_LINE = ("champion (program 3 of the run's 10 best, size 9, chosen on 20 fresh trials): "
                 "mean 25 on the same 100 trials; champion.sexpr, champion.py")  # fmt: skip


@pytest.mark.parametrize(
    ("fields", "expected"),
    [
        ({}, []),
        (VALIDATED, [VALIDATED_LINE]),
        (VALIDATED | CHAMPION | {"champion_fitness_trials": 100}, [VALIDATED_LINE, CHAMPION_LINE]),
        # a run written before summary.json's champion_trials was renamed
        (VALIDATED | CHAMPION | {"champion_trials": 100}, [VALIDATED_LINE, CHAMPION_LINE]),
        (VALIDATED | {"champion_fitness": None, "champion_failure": "x"}, [VALIDATED_LINE]),
    ],
)
def test_a_finished_run_ends_with_its_validated_best_and_its_champion(tmp_path, fields, expected):
    run = _finished(tmp_path)
    run.summary.write_text(json.dumps(json.loads(run.summary.read_text()) | fields))
    result = report(run.path)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[-1 - len(expected) : -1] == expected
    assert not lines[-2 - len(expected)].startswith(("validated", "champion"))


def _drop_column(run):
    lines = run.csv.read_text().splitlines()
    keep = [i for i, name in enumerate(lines[0].split(",")) if name != "best_so_far"]
    run.csv.write_text("\n".join(",".join(line.split(",")[i] for i in keep) for line in lines))


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (_drop_column, "expected the columns best_so_far, population_mean, got evaluation,"),
        (lambda run: run.csv.write_text(""), "expected the columns best_so_far, population_mean"),
        (lambda run: run.csv.write_text(run.csv.read_text().splitlines()[0] + "\n"),
         "has 0 rows, the checkpoint accounts for 80: rows were lost"),
        (lambda run: run.summary.write_text("{not json"), "cannot read"),
        (lambda run: run.summary.write_text("[1]"), "expected a JSON object, got list"),
    ],
)  # fmt: skip
def test_a_damaged_run_is_one_line_of_error_not_a_traceback(tmp_path, damage, message):
    run = _finished(tmp_path)
    damage(run)
    result = report(run.path)
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("Error: ") and message in result.stderr
    assert len(result.stderr.splitlines()) == 1 and result.stdout == ""


def test_a_multirun_directory_is_told_apart_from_a_run(tmp_path):
    # it has a params.toml too: it was told "no checkpoint ... was the run started?"
    (tmp_path / "params.toml").write_text("population = 4\n")
    (tmp_path / "multirun.json").write_text("{}")
    result = report(tmp_path)
    assert result.exit_code == 1
    assert "is a gp multirun directory: its report is" in result.stderr
    assert f"e.g. {tmp_path / 'run-000'}" in result.stderr


def _hand_made(tmp_path, made, diversity=True):
    """A run directory of small_params() (population 20) whose evolution.csv is ``made``:
    no evolution ran, the checkpoint accounts for no row."""
    run_dir, _ = new_run(tmp_path / "run", small_params())
    run_dir.release()  # a stopped run
    write(run_dir.csv, made, diversity)
    return run_dir


def _shrinking(rows):
    """Distinct programs: 1 to 20 over the initial population, then one fewer every 3
    evaluations, down to 4."""
    return [i + 1 if i < 20 else max(20 - (i - 20) // 3, 4) for i in range(rows)]


@pytest.mark.parametrize(
    ("novel", "flew", "expected"),
    [
        ("1" * 20 + "1" * 5 + "0" * 45, None, [
            "diversity: 4 distinct programs in the population (of 20), novel children 0 % over "
            "the last 20 evaluations; 25 of 70 evaluations flew",
            # row 24, the last novel child, is in every window of 20 up to row 43
            "converged at evaluation 44 (pseudo-generation 2): novel children below 5 % from "
            "there on, 12 distinct programs",
        ]),
        ("1" * 20 + "10" * 15, "1" * 50, [
            "diversity: 11 distinct programs in the population (of 20), novel children 50 % "
            "over the last 20 evaluations; 50 of 50 evaluations flew",
            "not converged",
        ]),
        ("1" * 20 + "0" * 19 + "1", None, [  # one in 20 is 5 %, not below
            "diversity: 14 distinct programs in the population (of 20), novel children 5 % "
            "over the last 20 evaluations; 21 of 40 evaluations flew",
            "not converged",
        ]),
        ("1" * 20 + "11000", None, [  # fewer children than a window
            "diversity: 19 distinct programs in the population (of 20), novel children 40 % "
            "over the last 5 evaluations; 22 of 25 evaluations flew",
            "not converged",
        ]),
        ("1" * 19 + "0", None, [  # the initial population, one program twice
            "diversity: 20 distinct programs in the population (of 20), no children bred yet; "
            "19 of 20 evaluations flew",
            "not converged",
        ]),
    ],
    ids=["converged", "half-novel", "5-percent", "part-window", "initial-only"],
)  # fmt: skip
def test_the_diversity_and_where_the_run_converged(tmp_path, novel, flew, expected):
    run_dir = _hand_made(tmp_path, rows(novel, _shrinking(len(novel)), flew))
    result = report(run_dir.path)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    after = lines.index(f"failures 0 of {len(novel)}") + 1
    assert lines[after:-1] == expected
    assert lines[-1] == f"redrew {run_dir.path / 'fitness.png'}"


def test_a_run_older_than_the_diversity_columns_says_nothing_of_them(tmp_path):
    run_dir = _hand_made(tmp_path, rows("1" * 25 + "0" * 45, diversity=False), diversity=False)
    result = report(run_dir.path)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[lines.index("failures 0 of 70") + 1 :] == [
        f"redrew {run_dir.path / 'fitness.png'}"
    ]
    assert (run_dir.path / "fitness.png").read_bytes()[:4] == b"\x89PNG"
