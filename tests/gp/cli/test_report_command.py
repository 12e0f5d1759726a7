"""gp report RUN_DIR: a run's state, running, stopped or finished, and its plot redrawn."""

import os

import pytest
from click.testing import CliRunner

from gp.cli import main
from gp.run.runner import execute, new_run
from tests.gp.fakes import CountingEvaluator, small_params
from tests.gp.run.test_resume import KilledError, kill_after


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
        f"run {run_dir.path}: stopped; go on with: gp evolve --resume {run_dir.path}"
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
