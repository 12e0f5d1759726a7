"""A run killed at any point and resumed ends exactly as one never interrupted."""

import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from gp.cli import main as gp_main
from gp.errors import GPError
from gp.evaluation.programs import command_name
from gp.run import runner as evolve_module
from gp.run.lock import DirectoryLock
from gp.run.rundir import TIMING_COLUMNS, RunDir
from gp.run.runner import execute, new_run, reopen_run
from tests.gp.fakes import MODES, CountingEvaluator, ObjectiveEvaluator, small_params
from tests.processes import descendants, gone

TYPED_GP = command_name("gp")  # as the programs print it (.venv/bin/gp, not activated)

SLOW = pytest.mark.slow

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


@pytest.mark.parametrize("kill_at", [1, 20, 21, 79])  # initial phase, its end, bred, last
@pytest.mark.parametrize("checkpoint_seconds", [0.0, 1e9])
@pytest.mark.default_cases(3)  # every kill point but the last, checkpointing at each step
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


@pytest.mark.parametrize(
    ("kill_at", "checkpoint_seconds"),
    [  # the default suite keeps the middle kill point of each mode (its time budget)
        pytest.param(20, 0.0, marks=pytest.mark.slow),
        (45, 1e9),
        pytest.param(79, 0.0, marks=pytest.mark.slow),
    ],
)
@pytest.mark.parametrize(  # the default suite: islands alone, and all three together
    "mode", [m if m in ("islands", "nsga2-islands-trees") else pytest.param(m, marks=SLOW)
             for m in MODES],
)  # fmt: skip
def test_a_killed_nsga2_or_island_run_resumes_to_the_same_end(
    tmp_path, monkeypatch, mode, kill_at, checkpoint_seconds
):
    params = small_params().replace(**MODES[mode])
    whole, state = new_run(tmp_path / "whole", params)
    execute(whole, params, state, ObjectiveEvaluator(), show_progress=False)
    monkeypatch.setattr(evolve_module, "CHECKPOINT_SECONDS", checkpoint_seconds)
    run_dir, state = new_run(tmp_path / "killed", params)
    kill_after(run_dir, kill_at)
    with pytest.raises(KilledError):
        execute(run_dir, params, state, ObjectiveEvaluator(jitter=0.002), show_progress=False)
    run_dir, params_again, state = reopen_run(tmp_path / "killed", {"workers": 1})
    execute(run_dir, params_again, state, ObjectiveEvaluator(), show_progress=False)
    assert rows_without_timing(run_dir.path) == rows_without_timing(whole.path)
    assert best_of(run_dir.path) == best_of(whole.path)
    if params.selection == "nsga2":
        assert (run_dir.path / "front.csv").read_text() == (whole.path / "front.csv").read_text()


SEARCH = {  # issue 33's options, each and all at once
    "memory": {"program_memory": True, "memory_trials": 2, "reproduction_prob": 0.5,
               "crossover_prob": 0.5},
    "retries": {"clone_retries": 100, "reproduction_prob": 0.5, "crossover_prob": 0.5},
    "tournament-worst": {"replacement": "tournament-worst", "mutation_prob": 0.1,
                         "crossover_prob": 0.8},
    "all": {"program_memory": True, "memory_trials": 1, "clone_retries": 5,
            "replacement": "tournament-worst", "mutation_prob": 0.1, "crossover_prob": 0.8},
}  # fmt: skip


@pytest.mark.parametrize("search", SEARCH)
@pytest.mark.parametrize("kill_at", [20, 45, 79])
@pytest.mark.default_cases(len(SEARCH))  # each option killed once, at the initial phase's end
def test_a_killed_run_of_the_search_options_resumes_to_the_same_end(
    tmp_path, monkeypatch, search, kill_at
):
    params = small_params().replace(**SEARCH[search])
    whole = uninterrupted(tmp_path, params)
    monkeypatch.setattr(evolve_module, "CHECKPOINT_SECONDS", 0.0)
    run_dir, state = new_run(tmp_path / "killed", params)
    kill_after(run_dir, kill_at)
    with pytest.raises(KilledError):
        execute(run_dir, params, state, CountingEvaluator(jitter=0.002), show_progress=False)
    run_dir, params_again, state = reopen_run(tmp_path / "killed", {"workers": 1})
    execute(run_dir, params_again, state, CountingEvaluator(), show_progress=False)
    rows = rows_without_timing(run_dir.path)
    assert rows == rows_without_timing(whole)
    assert best_of(run_dir.path) == best_of(whole)
    # copies, or programs remembered, took their fitness without flying (with 100 retries a
    # copy is all but always bred again: its program is its parent's, in the population)
    assert any(row["flew"] == "0" for row in rows) == (search != "retries")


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


def test_reopening_a_run_removes_what_a_killed_run_was_writing(tmp_path):
    run = RunDir.create(tmp_path / "run", small_params())
    run.release()
    ended = subprocess.Popen(["true"])
    ended.wait()  # a writer killed between writing and renaming, say
    stale = [
        run.individuals / f".ind-000025.json.{ended.pid}.0.tmp",
        run.path / f".evolution.csv.{ended.pid}.0.tmp",
    ]
    for path in stale:
        path.write_text("half")
    reopened = RunDir.open(run.path)
    reopened.release()
    assert not any(path.exists() for path in stale)
    assert run.csv.is_file() and run.params_file.is_file()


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


# --- issue 8: one writer per run directory, and a resume that verifies what it goes on from


def test_a_second_writer_is_refused_naming_the_holder(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    holder = f"in use by process {os.getpid()}"
    with pytest.raises(GPError, match=holder):
        reopen_run(tmp_path / "run", {})
    with pytest.raises(GPError, match=holder):
        new_run(tmp_path / "run", params, force=True)  # --force does not delete it under it
    assert run_dir.params_file.is_file()
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    reopen_run(tmp_path / "run", {})[0].release()  # free again once the run ended


def damage_rows(run):
    lines = (run / "evolution.csv").read_text().splitlines(keepends=True)
    (run / "evolution.csv").write_text("".join(lines[:25]))


def edit_population(run):
    text = (run / "params.toml").read_text().replace("population = 20", "population = 7")
    (run / "params.toml").write_text(text)


def edit_checkpoint(change):
    def damage(run):
        data = json.loads((run / "checkpoint.json").read_text())
        change(data)
        (run / "checkpoint.json").write_text(json.dumps(data))

    return damage


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (damage_rows, "evolution.csv has 24 rows, the checkpoint accounts for 80: rows were lost"),
        (lambda run: shutil.rmtree(run / "individuals"), "individuals is missing"),
        (edit_population, "params.toml differs from the checkpoint: population 7 (the run was "
                          "made with 20)"),
        (lambda run: (run / "checkpoint.json").write_text("[1, 2, 3]"),
         "expected a JSON object, got list"),
        (edit_checkpoint(lambda d: d.update(inserted=1000)), "impossible counters"),
        (edit_checkpoint(lambda d: d.update(failures=-2)), "impossible counters"),
        # a huge next evaluation is refused at once (it built a list of that many numbers)
        (edit_checkpoint(lambda d: d.update(next_evaluation=10**9)), "impossible counters"),
        (edit_checkpoint(lambda d: d.update(next_evaluation=10**20)), "impossible counters"),
        (edit_checkpoint(lambda d: d["params"].update(seed=1)), "do not match their digest"),
        (lambda run: (run / "evolution.csv").unlink(), "cannot read"),
        (lambda run: (run / "checkpoint.json").unlink(), "no checkpoint"),
    ],
)  # fmt: skip
def test_resume_refuses_a_run_directory_that_does_not_match_its_checkpoint(
    tmp_path, damage, message
):
    whole = uninterrupted(tmp_path, small_params())
    damage(whole)
    result = CliRunner().invoke(gp_main, ["evolve", "--resume", str(whole)])
    assert result.exit_code == 1, result.output
    assert message in result.stderr and "Traceback" not in result.output
    again = CliRunner().invoke(gp_main, ["evolve", "--resume", str(whole)])
    assert "in use" not in again.stderr


def test_the_csv_is_rewritten_atomically_on_resume(tmp_path, monkeypatch):
    whole = uninterrupted(tmp_path, small_params())
    before = (whole / "evolution.csv").read_text()

    def full(path, data):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr("gp.run.rundir.write_atomically", full)
    with pytest.raises(GPError, match="cannot write .*evolution.csv: No space left on device"):
        reopen_run(whole, {})
    assert (whole / "evolution.csv").read_text() == before


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_full_disk_while_logging_a_failure_names_the_file(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    run_dir.failures.symlink_to("/dev/full")
    with pytest.raises(GPError, match="cannot write .*failures.log: No space left on device"):
        execute(run_dir, params, state, CountingEvaluator(fail_every=10), show_progress=False)


def test_a_finished_run_is_extended_by_a_larger_evaluations(tmp_path):
    whole = uninterrupted(tmp_path, small_params())
    with pytest.raises(GPError, match="expected at least the run's 80, got 60"):
        reopen_run(whole, {"evaluations": 60})
    run_dir, params, state = reopen_run(whole, {"evaluations": 120})
    assert not run_dir.summary.exists()  # no longer a finished run
    summary = execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    assert summary["evaluations"] == 120
    assert [int(r["evaluation"]) for r in rows_without_timing(whole)] == list(range(120))
    assert "evaluations = 120" in (whole / "params.toml").read_text()
    reopen_run(whole, {})[0].release()  # the checkpoint agrees with params.toml


# long enough to outlast the gp commands run beside it (the tests stop it with a signal):
# 400 evaluations ended within those commands' own start-up once a run got faster
LONG = ["--population", "6", "--evaluations", "4000", "--trials", "1", "--set", "time=8"]


@pytest.mark.slow  # about 11 s; test_a_second_writer_is_refused_naming_the_holder is in-process
def test_a_real_run_refuses_a_second_writer_and_stops_cleanly_on_sigterm(tmp_path):
    """Two gp evolve --resume on one directory wrote duplicate rows; --force deleted a run
    under its writer (issue 8, item 2). SIGTERM ends a run as Ctrl-C, servers included."""
    run = tmp_path / "run"
    first = subprocess.Popen([GP, "evolve", *LONG, "--workers", "1", "--out", str(run)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    _wait_for_rows(run / "evolution.csv", 8, first)
    servers = descendants(first.pid)
    second = subprocess.run([GP, "evolve", "--resume", str(run)], capture_output=True, text=True)
    forced = subprocess.run([GP, "evolve", *LONG, "--out", str(run), "--force"],
                            capture_output=True, text=True)  # fmt: skip
    first.send_signal(signal.SIGTERM)
    _, stderr = first.communicate(timeout=60)
    assert second.returncode == 1, second.stderr
    assert f"run directory {run} is in use by process {first.pid}" in second.stderr
    assert forced.returncode == 1 and f"in use by process {first.pid}" in forced.stderr
    assert first.returncode == 1
    assert f"interrupted; go on with: {TYPED_GP} evolve --resume {run}" in stderr
    assert len(servers) >= 2 and all(gone(pid) for pid in servers)
    evaluations = [int(r["evaluation"]) for r in rows_without_timing(run)]
    assert evaluations == list(range(len(evaluations)))  # no row twice
    assert DirectoryLock(run, "run directory").holder() is None


# --- a map file edited between a kill and --resume (params.toml holds only its path)

BASELINE = Path(__file__).parents[3] / "simulator" / "maps" / "baseline.toml"


def move_start(path):
    path.write_text(path.read_text().replace("start = [0.0, 0.0, 0.0]", "start = [5.0, 0.0, 0.0]"))


def forget_map_digest(run):
    """A checkpoint as gp wrote it before it recorded the map's digest."""
    data = json.loads((run / "checkpoint.json").read_text())
    del data["map_sha256"]
    (run / "checkpoint.json").write_text(json.dumps(data))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda arena, run: None, None),
        (lambda arena, run: arena.write_text(arena.read_text()), None),  # rewritten, same bytes
        (lambda arena, run: forget_map_digest(run), None),  # an older checkpoint still loads
        (lambda arena, run: move_start(arena), "the map file {arena} changed since the run"),
        (lambda arena, run: arena.unlink(), "cannot read the map file {arena}: No such file"),
    ],
)  # fmt: skip
@pytest.mark.default_cases(1)
def test_a_map_file_edited_before_resume_is_refused(tmp_path, change, message):
    arena = tmp_path / "arena.toml"
    shutil.copy(BASELINE, arena)
    params = small_params().replace(map=str(arena))
    whole = uninterrupted(tmp_path, params)
    run_dir, state = new_run(tmp_path / "killed", params)
    assert json.loads(run_dir.checkpoint.read_text())["map_sha256"] is not None
    kill_after(run_dir, 30)
    with pytest.raises(KilledError):
        execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    change(arena, run_dir.path)
    result = CliRunner().invoke(gp_main, ["evolve", "--resume", str(run_dir.path), "--dry-run"])
    assert result.exit_code == 0  # --dry-run only prints the parameters
    if message is not None:
        with pytest.raises(GPError, match=re.escape(message.format(arena=arena))):
            reopen_run(run_dir.path, {})
        return
    run_dir, params, state = reopen_run(run_dir.path, {})
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    assert rows_without_timing(run_dir.path) == rows_without_timing(whole)
    recorded = json.loads(run_dir.checkpoint.read_text())["map_sha256"]
    assert recorded == json.loads((whole / "checkpoint.json").read_text())["map_sha256"]


def test_a_shipped_map_records_no_digest(tmp_path):
    run_dir, _ = new_run(tmp_path / "run", small_params())
    run_dir.release()
    assert json.loads(run_dir.checkpoint.read_text())["map_sha256"] is None


@pytest.mark.slow  # about 15 s: the in-process test above covers the same logic by default
def test_a_real_run_refuses_a_map_file_edited_after_sigkill(tmp_path):
    arena = tmp_path / "arena.toml"
    shutil.copy(BASELINE, arena)
    killed = tmp_path / "killed"
    process = subprocess.Popen(
        [GP, "evolve", *LONG, "--workers", "1", "--map", str(arena), "--out", str(killed)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    _wait_for_rows(killed / "evolution.csv", 8, process)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    move_start(arena)
    resumed = subprocess.run([GP, "evolve", "--resume", str(killed)], capture_output=True,
                             text=True)  # fmt: skip
    assert resumed.returncode == 1
    assert f"the map file {arena} changed since the run started" in resumed.stderr
    assert "Traceback" not in resumed.stderr
