"""A run killed at any point and resumed ends exactly as one never interrupted."""

import csv
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gp import evolve as evolve_module
from gp.errors import GPError
from gp.evolve import execute, new_run, reopen_run
from gp.rundir import TIMING_COLUMNS, RunDir
from tests.gp.fakes import CountingEvaluator, small_params

GP = str(Path(sys.executable).parent / "gp")


class KilledError(Exception):
    pass


def rows_without_timing(run_path):
    with open(Path(run_path) / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


def best_of(run_path):
    return (Path(run_path) / "best.sexpr").read_text()


def uninterrupted(tmp_path, params):
    run_dir, state = new_run(tmp_path / "whole", params)
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    return run_dir.path


def kill_after(run_dir, rows):
    """Make the run die right after writing row ``rows``, before its checkpoint."""
    append = run_dir.append
    written = []

    def append_then_die(row):
        append(row)
        written.append(row)
        if len(written) == rows:
            raise KilledError

    run_dir.append = append_then_die


@pytest.mark.parametrize("checkpoint_seconds", [0.0, 1e9])
@pytest.mark.parametrize("kill_at", [1, 20, 21, 79])  # initial phase, its end, bred, last
def test_a_killed_run_resumes_to_the_same_end(tmp_path, monkeypatch, kill_at, checkpoint_seconds):
    params = small_params()
    whole = uninterrupted(tmp_path, params)
    monkeypatch.setattr(evolve_module, "CHECKPOINT_SECONDS", checkpoint_seconds)
    run_dir, state = new_run(tmp_path / "killed", params)
    kill_after(run_dir, kill_at)
    with pytest.raises(KilledError):
        execute(run_dir, params, state, CountingEvaluator(jitter=0.002), show_progress=False)
    run_dir, params_again, state = reopen_run(tmp_path / "killed", {"workers": 3})
    assert params_again == params.replace(workers=3)
    execute(run_dir, params_again, state, CountingEvaluator(), show_progress=False)
    assert rows_without_timing(run_dir.path) == rows_without_timing(whole)
    assert best_of(run_dir.path) == best_of(whole)


def test_a_resumed_run_logs_each_failure_once(tmp_path, monkeypatch):
    params = small_params()
    whole, _ = new_run(tmp_path / "whole", params)
    execute(whole, params, _, CountingEvaluator(fail_every=10), show_progress=False)
    monkeypatch.setattr(evolve_module, "CHECKPOINT_SECONDS", 1e9)  # checkpoint lags: redo
    run_dir, state = new_run(tmp_path / "killed", params)
    kill_after(run_dir, 75)
    with pytest.raises(KilledError):
        execute(run_dir, params, state, CountingEvaluator(fail_every=10), show_progress=False)
    run_dir, params, state = reopen_run(tmp_path / "killed", {})
    execute(run_dir, params, state, CountingEvaluator(fail_every=10), show_progress=False)
    expected = failure_headers(whole.failures)
    assert [evaluation for evaluation, _ in expected] == [str(e) for e in range(3, 80, 10)]
    assert failure_headers(run_dir.failures) == expected


def failure_headers(log):
    """(evaluation, seed) of every failures.log entry (tracebacks vary with thread timing)."""
    return re.findall(r"^evaluation (\d+) \(seed (\d+)\)", log.read_text(), re.MULTILINE)


def test_resuming_a_finished_run_changes_nothing(tmp_path):
    whole = uninterrupted(tmp_path, small_params())
    before = rows_without_timing(whole)
    run_dir, params, state = reopen_run(whole, {})
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    assert rows_without_timing(whole) == before


@pytest.mark.parametrize(
    ("changes", "message"),
    [({"population": 5}, "cannot change population"), ({"seed": 1}, "cannot change seed")],
)
def test_resume_keeps_the_parameters_that_change_results(tmp_path, changes, message):
    whole = uninterrupted(tmp_path, small_params())
    with pytest.raises(GPError, match=message):
        reopen_run(whole, changes)


def test_resume_needs_a_run_directory(tmp_path):
    with pytest.raises(GPError, match="not a run directory"):
        reopen_run(tmp_path, {})
    RunDir.create(tmp_path / "run", small_params()).checkpoint.unlink(missing_ok=True)
    with pytest.raises(GPError, match="no checkpoint"):
        reopen_run(tmp_path / "run", {})


REAL = ["--population", "6", "--evaluations", "30", "--trials", "1", "--set", "time=8"]


@pytest.mark.slow  # about 10 s; the in-process kills above cover the same logic by default
def test_a_real_run_killed_with_sigkill_resumes_to_the_same_end(tmp_path):
    """Through the real gp, convert and simulate programs: kill -9, then --resume."""
    subprocess.run([GP, "evolve", *REAL, "--workers", "2", "--out", str(tmp_path / "whole")],
                   check=True, capture_output=True)  # fmt: skip
    killed = tmp_path / "killed"
    process = subprocess.Popen(
        [GP, "evolve", *REAL, "--workers", "1", "--out", str(killed)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    _wait_for_rows(killed / "evolution.csv", 12, process)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert len(rows_without_timing(killed)) < 30
    resumed = subprocess.run([GP, "evolve", "--resume", str(killed), "--workers", "2"],
                             capture_output=True, text=True)  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr
    assert rows_without_timing(killed) == rows_without_timing(tmp_path / "whole")
    assert best_of(killed) == best_of(tmp_path / "whole")


def _wait_for_rows(path, rows, process, limit=60.0):
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline and process.poll() is None:
        if path.exists() and len(path.read_text().splitlines()) > rows:
            return
        time.sleep(0.05)
    raise AssertionError(f"the run did not reach {rows} rows")
