"""Many runs: seeds, sharing the workers, the aggregate of made-up runs, and a real one."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from gp.cli import main
from gp.errors import GPError
from gp.evaluation.programs import command_name
from gp.experiments import multirun as multirun_module
from gp.experiments.multirun import evolve_args, share_workers
from gp.experiments.multirun_children import Children
from gp.experiments.multirun_plan import plan_runs, run_seeds
from gp.params import Params, to_toml
from gp.run.lock import DirectoryLock
from tests.gp.interrupt import as_at_a_terminal
from tests.processes import descendants, gone

GP = command_name("gp")  # as the programs print it (.venv/bin/gp, not activated)


def test_run_r_has_the_seed_base_plus_r():
    assert run_seeds(4357, 4) == [4357, 4358, 4359, 4360]


@pytest.mark.parametrize(
    ("workers", "runs", "expected"),
    [(2, 10, (2, 1)), (8, 2, (2, 4)), (7, 2, (2, 3)), (1, 5, (1, 1)), (4, 0, (1, 4))],
)
def test_workers_are_shared_out_between_runs(workers, runs, expected):
    assert share_workers(workers, runs) == expected


def test_a_new_run_is_evolved_with_its_seed_and_a_started_one_resumed(tmp_path):
    new, started = plan_runs(tmp_path, 100, 2)
    started.path.mkdir()
    args = evolve_args(new, tmp_path / "params.toml", 3)
    assert args[1:] == ["evolve", "--params", str(tmp_path / "params.toml"), "--seed", "100"] + [
        "--workers",
        "3",
        "--out",
        str(tmp_path / "run-000"),
        "--quiet",
    ]
    assert evolve_args(started, tmp_path / "params.toml", 1)[1:4] == [
        "evolve",
        "--resume",
        str(tmp_path / "run-001"),
    ]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--population", "4"], "--runs is required"),
        (
            ["--runs", "2", "--out", "."],
            "already exists: choose another --out, --resume . to go "
            "on with it, or --force to replace it",
        ),
        (
            ["--runs", "2", "--out", ".", "--force"],
            "--force will not remove .: it is not a multirun directory",
        ),
        (["--resume", ".", "--runs", "2"], "give only --workers"),
        (["--resume", "."], "not a multirun directory"),
    ],
)
def test_multirun_cli_refuses_bad_requests(tmp_path, monkeypatch, args, message):
    (tmp_path / "something").write_text("")
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, ["multirun", *args])
    assert result.exit_code == 1
    assert message in result.output and "Traceback" not in result.output
    assert (tmp_path / "something").exists()


def test_a_resume_never_starts_a_run_that_another_process_writes(tmp_path):
    multidir = tmp_path / "multi"
    (multidir / "run-001").mkdir(parents=True)
    (multidir / "params.toml").write_text(to_toml(Params(population=4, evaluations=4)))
    (multidir / "multirun.json").write_text(json.dumps({"runs": 2, "base_seed": 1}))
    holder = DirectoryLock(multidir / "run-001", "run")
    holder.acquire()  # as an orphaned gp evolve of a killed multirun would
    try:
        result = CliRunner().invoke(main, ["multirun", "--resume", str(multidir)])
    finally:
        holder.release()
    assert result.exit_code == 1
    assert f"run-001 is still being written by process {os.getpid()}" in result.stderr
    assert not (multidir / "run-000").exists()  # nothing was started


def test_one_multirun_at_a_time_per_directory(tmp_path):
    (tmp_path / "multirun.json").write_text(json.dumps({"runs": 1, "base_seed": 1}))
    (tmp_path / "params.toml").write_text(to_toml(Params(population=4, evaluations=4)))
    with DirectoryLock(tmp_path, "multirun directory"):
        result = CliRunner().invoke(main, ["multirun", "--resume", str(tmp_path)])
    assert result.exit_code == 1 and "is in use by process" in result.stderr


SPAWNER = textwrap.dedent(
    """\
    import signal, subprocess, sys, time
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    print(child.pid, flush=True)
    time.sleep(60)
    """
)


def test_stopping_the_children_ends_them_and_what_they_started(tmp_path):
    children = Children()
    log = tmp_path / "child.log"
    thread = threading.Thread(target=children.run, args=([sys.executable, "-c", SPAWNER], log))
    thread.start()
    deadline = time.monotonic() + 10
    while not (log.exists() and log.read_text().strip()) and time.monotonic() < deadline:
        time.sleep(0.05)
    grandchild = int(log.read_text())
    children.stop(grace=1.0)
    thread.join(timeout=10)
    assert not thread.is_alive() and gone(grandchild)
    assert children.run([sys.executable, "-c", "pass"], log) < 0  # nothing starts any more


TINY = ["--population", "4", "--evaluations", "6", "--trials", "1", "--set", "time=8",
        "--set", "validation_trials=0"]  # fmt: skip


def gp_multirun(*args):
    gp = Path(sys.executable).parent / "gp"
    done = subprocess.run([str(gp), "multirun", *args], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done


@pytest.mark.slow  # a real multirun: about 12 s
def test_a_small_multirun_through_the_real_programs(tmp_path):
    (tmp_path / "multirun.json").write_text("{}")  # an old multirun, replaced by --force
    (tmp_path / "old.txt").write_text("old")
    done = gp_multirun(
        "--runs", "2", *TINY, "--seed", "11", "--workers", "2", "--out", str(tmp_path), "--force"
    )
    assert not (tmp_path / "old.txt").exists()
    assert done.stdout.rstrip().endswith("; 0 of 12 evaluations failed")
    lines = done.stderr.splitlines()  # progress on stderr, the result on stdout
    progress = [line for line in lines if line.startswith("multirun: ")][-1]
    assert progress.startswith("multirun: 12/12 evaluations  2/2 runs finished  best ")
    assert f"wrote in {tmp_path}: runs.csv, aggregate.json, report.md, progress.png" in (
        done.stderr
    )  # then what to look at next
    assert lines[-4:-2] == ["next:", f"  cat {tmp_path / 'report.md'}"], done.stderr
    summaries = [
        json.loads((tmp_path / d / "summary.json").read_text()) for d in ("run-000", "run-001")
    ]
    assert [s["seed"] for s in summaries] == [11, 12]
    best = min(summaries, key=lambda s: s["best_fitness"])
    assert (tmp_path / "best.sexpr").read_text().strip() == best["best_sexpr"]
    result = json.loads((tmp_path / "aggregate.json").read_text())
    assert result["best_of_run_fitness"]["min"] == best["best_fitness"]
    assert result["judged_by"] == "best_fitness"  # validation_trials = 0: no champion either
    assert done.stdout.startswith("2 runs, judged by best-of-run fitness: mean ")


# issue 10: a multirun stopped after claiming --out left a directory --force refused
@pytest.mark.parametrize(
    ("args", "left"),
    [
        (["--cluster", "bogus"], None),  # a user error found before any work: nothing made
        (None, [".lock", ".multirun", "logs/", "logs/run-001.log"]),  # before multirun.json
    ],
)
@pytest.mark.default_cases(1)
def test_a_failed_multirun_leaves_nothing_or_what_force_replaces(tmp_path, args, left):
    out = tmp_path / "out"
    if args is not None:
        result = CliRunner().invoke(
            main, ["multirun", "--runs", "2", *TINY, *args, "--out", str(out)]
        )
        assert result.exit_code == 1 and "Traceback" not in result.output
        assert not out.exists()
        return
    out.mkdir()
    for entry in left:  # what an interrupted multirun leaves in that moment
        (out / entry).mkdir(parents=True) if entry.endswith("/") else (out / entry).touch()
    gp_multirun("--runs", "1", *TINY, "--workers", "1", "--out", str(out), "--force")
    assert (out / "aggregate.json").is_file()
    assert sorted(p.name for p in (out / "logs").iterdir()) == ["run-000.log"]


@pytest.mark.slow
def test_a_resumed_multirun_redoes_a_lost_run_identically(tmp_path):
    gp_multirun("--runs", "2", *TINY, "--workers", "2", "--out", str(tmp_path))
    before = (tmp_path / "runs.csv").read_text()
    subprocess.run(["rm", "-r", str(tmp_path / "run-001"), str(tmp_path / "runs.csv")], check=True)
    gp_multirun("--resume", str(tmp_path), "--workers", "1")

    def untimed(text):
        return [line.rsplit(",", 2)[0] for line in text.splitlines()]  # drop wall_seconds

    assert untimed((tmp_path / "runs.csv").read_text()) == untimed(before)


LONGER = ["--population", "4", "--evaluations", "200", "--trials", "1", "--set", "time=8",
          "--set", "validation_trials=0"]  # fmt: skip


def start_multirun(out):
    gp = Path(sys.executable).parent / "gp"
    process = subprocess.Popen(
        [str(gp), "multirun", "--runs", "2", *LONGER, "--workers", "2", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=as_at_a_terminal,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # until both runs have rows, so their servers run
        rows = [out / f"run-00{r}" / "evolution.csv" for r in (0, 1)]
        if all(p.exists() and len(p.read_text().splitlines()) > 5 for p in rows):
            return process, descendants(process.pid)
        time.sleep(0.1)
    raise AssertionError("the runs did not start")


@pytest.mark.slow  # about 15 s
@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGINT])
def test_an_interrupted_multirun_stops_its_runs_and_says_how_to_go_on(tmp_path, how):
    process, tree = start_multirun(tmp_path)
    process.send_signal(how)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 1
    assert stderr.splitlines()[-1] == (
        f"Error: interrupted: the runs were stopped; go on with: {GP} multirun --resume {tmp_path}"
    )
    assert len(tree) >= 4 and all(gone(pid) for pid in tree)  # 2 runs, their servers


@pytest.mark.slow  # about 40 s
def test_kill_9_of_a_multirun_ends_its_runs_and_the_resume_finishes_them(tmp_path):
    process, tree = start_multirun(tmp_path)
    process.kill()
    process.communicate()
    assert all(gone(pid, within=10) for pid in tree), "orphans of the multirun still run"
    gp_multirun("--resume", str(tmp_path), "--workers", "2")
    for run in ("run-000", "run-001"):
        rows = (tmp_path / run / "evolution.csv").read_text().splitlines()[1:]
        assert [int(r.split(",")[0]) for r in rows] == list(range(200))


# --- runs that stop (a lost scheduler): say so, say how to go on, keep the earlier logs

LOST = ("Error: lost the Dask scheduler at tcp://127.0.0.1:9 (scheduler-connection-lost); the "
        "run stopped at its last checkpoint: go on with gp evolve --resume RUN")  # fmt: skip


def failure(tmp_path, index, error, finished=False):
    run = plan_runs(tmp_path, 100, 3)[index]
    run.path.mkdir(exist_ok=True)
    if finished:
        (run.path / "summary.json").write_text("{}")
    return multirun_module.Failure(run, 1, error.removeprefix("Error: "), tmp_path / "logs" / "x")


@pytest.mark.parametrize(
    ("made", "finished", "expected"),
    [
        ([(0, LOST), (1, LOST)], 0,
         "the runs stopped: lost the Dask scheduler at tcp://127.0.0.1:9; 2 of 3 runs "
         f"unfinished (see DIR/logs); go on with: {GP} multirun --resume DIR"),
        ([(0, LOST), (1, LOST.replace("scheduler-connection-lost", "in <TCP (closed)>: reset"))],
         0, "the runs stopped: lost the Dask scheduler at tcp://127.0.0.1:9; 2 of 3 runs"),
        ([(0, LOST)], 2, "1 of 3 runs unfinished (see DIR/logs); the 2 finished are aggregated"),
        ([(0, LOST), (1, "Error: every one of the 6 evaluations failed")], 0,
         "no run finished: run 0 (seed 100) stopped: lost the Dask scheduler"),
        ([(0, "")], 0, "no run finished: run 0 (seed 100) stopped with exit 1 (see DIR/logs/x); "
                       f"go on with: {GP} multirun --resume DIR"),
        ([(0, "Error: every one of the 6 evaluations failed", True)], 2,
         "1 of 3 runs did not end well: run 0 (seed 100) failed: every one of the 6 evaluations "
         "failed (see DIR/logs/x); the 2 finished are aggregated"),
    ],
)  # fmt: skip
def test_a_multirun_says_which_runs_stopped_and_how_to_go_on(tmp_path, made, finished, expected):
    failures = [failure(tmp_path, *entry) for entry in made]
    message = multirun_module.failure_message(failures, 3, finished, tmp_path)
    assert expected.replace("DIR", str(tmp_path)) in message
    assert ("go on with" in message) == any(f.stopped for f in failures)


def test_runs_that_lose_their_scheduler_stop_the_multirun_and_their_logs_are_kept(
    tmp_path, monkeypatch
):
    """Each run a real program that prints what gp evolve prints when its scheduler goes."""
    lost = f"import sys; sys.stderr.write({LOST!r} + '\\n'); sys.exit(1)"

    def stand_in(run, params_file, workers, cluster=None):
        run.path.mkdir(exist_ok=True)
        return [sys.executable, "-c", lost]

    monkeypatch.setattr(multirun_module, "evolve_args", stand_in)
    for _ in range(2):  # the second is a resume: the first attempt's log stays
        with pytest.raises(GPError) as caught:
            multirun_module.multirun(tmp_path, to_toml(Params()), 100, 2, 2)
        assert str(caught.value) == (
            "the runs stopped: lost the Dask scheduler at tcp://127.0.0.1:9; 2 of 2 runs "
            f"unfinished (see {tmp_path / 'logs'}); "
            f"go on with: {GP} multirun --resume {tmp_path}"
        )
    log = (tmp_path / "logs" / "run-001.log").read_text().splitlines()
    assert [line.startswith("--- ") for line in log] == [True, False, True, False]
    assert log[1] == log[3] == LOST and log[0].endswith(f": -c {lost}")
