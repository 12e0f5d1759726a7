"""gp evolve on a real Dask cluster: the same run as the local pool's, whatever happens to it."""

import contextlib
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gp.cluster import client as cluster_module
from gp.cluster.client import open_cluster, parse_address
from gp.errors import GPError
from gp.evaluation.individual import FileEvaluator
from gp.evaluation.programs import command_name
from gp.run.runner import execute, new_run
from tests.gp.dask_processes import DaskProcesses, free_port, rows, until
from tests.gp.interrupt import as_at_a_terminal
from tests.gp.run.test_resume import best_of, rows_without_timing
from tests.gp.test_end_to_end import FAILING, failing_simulate

GP = command_name("gp")  # as the programs print it (.venv/bin/gp, not activated)

BIN = Path(sys.executable).parent
SMALL = ["--population", "6", "--evaluations", "16", "--trials", "2", "--set", "time=10"]
LONGER = ["--population", "8", "--evaluations", "48", "--trials", "2", "--set", "time=20"]
BASELINE = Path(__file__).parents[3] / "simulator" / "maps" / "baseline.toml"


def gp_evolve(*args, check=True, timeout=300):
    done = subprocess.run(
        [str(BIN / "gp"), "evolve", *args, "--quiet"], capture_output=True, text=True,
        timeout=timeout,
    )  # fmt: skip
    assert not check or done.returncode == 0, done.stderr
    return done


def summary_fitness(run):
    summary = json.loads((run / "summary.json").read_text())
    return summary["best_fitness"], summary["best_evaluation"], summary["best_seed"]


def individuals(run):
    """Every individual's files, the run directory's own path written as RUN."""
    folder = run / "individuals"
    return {p.name: p.read_text().replace(str(folder), "RUN") for p in sorted(folder.iterdir())}


def assert_same_run(run, local):
    assert rows_without_timing(run) == rows_without_timing(local)
    assert best_of(run) == best_of(local)
    assert summary_fitness(run) == summary_fitness(local)
    assert individuals(run) == individuals(local)
    assert not (run / "failures.log").exists()


@pytest.mark.parametrize(
    ("text", "expected"),
    [("local:3", (True, 3)), ("tcp://127.0.0.1:8786", (False, 0)), ("tcp://[::1]:1", (False, 0))],
)
def test_cluster_addresses(text, expected):
    address = parse_address(text)
    assert (address.local, address.workers) == expected
    assert parse_address("local").workers >= 1  # one per core


@pytest.mark.parametrize(
    "text", ["local:0", "local:100000", "tcp://host", "tcp://h:99999", "8786", "udp://h:1"]
)
def test_a_bad_cluster_address_is_refused_with_what_was_expected(text):
    with pytest.raises(GPError, match=r"expected tcp://HOST:PORT .* or local\[:N\]"):
        parse_address(text)


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_bad_address_on_the_command_line_is_one_line_and_no_run_directory(tmp_path):
    done = gp_evolve(*SMALL, "--out", str(tmp_path / "run"), "--cluster", "tcp:/x", check=False)
    assert done.returncode == 1
    assert done.stderr.startswith("Error: --cluster: expected tcp://HOST:PORT")
    assert len(done.stderr.splitlines()) == 1 and not (tmp_path / "run").exists()


@pytest.mark.parametrize("text", ["foo", "local:0", "local:-1"])
@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_dry_run_refuses_a_bad_cluster_address_too(text):
    done = gp_evolve(*SMALL, "--dry-run", "--cluster", text, check=False)
    assert done.returncode == 1 and done.stdout == ""  # it exited 0 with the parameters
    assert done.stderr.startswith("Error: --cluster: expected tcp://HOST:PORT")


TINY = ["--population", "4", "--evaluations", "8", "--trials", "1", "--set", "time=5"]


@pytest.mark.slow  # a local cluster, twice: about 18 s
@pytest.mark.parametrize(
    ("options", "shown"),
    [(["--quiet"], []), ([], ["dask cluster tcp://127.0.0.1:", "1 workers, 1 threads"])],
)
def test_quiet_prints_nothing_on_stderr_not_even_the_cluster(tmp_path, options, shown):
    done = subprocess.run(
        [str(BIN / "gp"), "evolve", *TINY, "--set", "validation_trials=0", "--cluster",
         "local:1", "--out", str(tmp_path / "run"), *options],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert all(text in done.stderr for text in shown)
    assert (done.stderr == "") == (not shown)
    assert "best fitness" in done.stdout  # the result is not progress: --quiet keeps it


def test_an_unreachable_scheduler_is_an_error_naming_it(monkeypatch):
    monkeypatch.setattr(cluster_module, "CONNECT_SECONDS", 1.0)
    address = f"tcp://127.0.0.1:{free_port()}"  # nobody listens there
    expected = f"--cluster {address}: cannot reach a Dask scheduler"
    with pytest.raises(GPError, match=expected), open_cluster(address):
        pass


@pytest.fixture(scope="module")
def map_file(tmp_path_factory):
    """A map file of the user's (the baseline, renamed): the workers get it as text."""
    path = tmp_path_factory.mktemp("maps") / "arena.toml"
    path.write_text(BASELINE.read_text().replace('name = "baseline"', 'name = "arena"'))
    return path


@pytest.fixture(scope="module")
def local_run(tmp_path_factory, map_file):
    out = tmp_path_factory.mktemp("local") / "run"
    gp_evolve(*SMALL, "--map", str(map_file), "--workers", "2", "--out", str(out))
    return out


@pytest.mark.slow  # a local cluster and a local run: about 19 s
def test_a_local_cluster_gives_the_local_pools_run(tmp_path, local_run, map_file):
    out = tmp_path / "run"
    done = subprocess.run(
        [str(BIN / "gp"), "evolve", *SMALL, "--map", str(map_file), "--cluster", "local:2",
         "--out", str(out)], capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "dask cluster tcp://127.0.0.1:" in done.stderr and "2 workers, 2 threads" in done.stderr
    assert "dashboard http://127.0.0.1:" in done.stderr
    assert_same_run(out, local_run)
    summary, local = (json.loads((r / "summary.json").read_text()) for r in (out, local_run))
    assert summary["workers"] == 4  # 2 per thread
    validation = {k: v for k, v in summary.items() if k.startswith("validat")}
    assert validation["validated_fitness"] is not None  # flown on the workers, 4 chunks
    assert validation == {k: v for k, v in local.items() if k.startswith("validat")}
    report = json.loads((out / "individuals" / "ind-000003.json").read_text())
    assert report["controller"] == str(out / "individuals" / "ind-000003.py")
    assert report["map"]["name"] == "arena"  # the user's map, flown on the worker


SEARCH = ["--set", "program_memory=true", "--set", "memory_trials=2", "--set", "clone_retries=2",
          "--set", "replacement=tournament-worst", "--set", "mutation_prob=0.1", "--set",
          "crossover_prob=0.8", "--set", "champions=3", "--set", "champion_trials=4"]  # fmt: skip


@pytest.mark.slow  # a local cluster and a local run of the search options: about 25 s
def test_a_local_cluster_gives_the_local_run_with_every_search_option(tmp_path):
    local, cluster = tmp_path / "local", tmp_path / "cluster"
    gp_evolve(*SMALL, "--evaluations", "24", *SEARCH, "--workers", "2", "--out", str(local))
    gp_evolve(*SMALL, "--evaluations", "24", *SEARCH, "--cluster", "local:2", "--out",
              str(cluster))  # fmt: skip
    assert rows_without_timing(cluster) == rows_without_timing(local)
    assert best_of(cluster) == best_of(local)
    summaries = [json.loads((r / "summary.json").read_text()) for r in (cluster, local)]
    chosen = [{k: v for k, v in s.items() if k.startswith("champion")} for s in summaries]
    assert chosen[0] == chosen[1] and chosen[0]["champion_fitness"] is not None
    assert (cluster / "champions.csv").read_text() == (local / "champions.csv").read_text()


@pytest.mark.slow  # a local cluster and a local run, half their evaluations failing: about 15 s
def test_an_evaluation_that_fails_on_a_worker_is_the_worst_fitness_and_logged(tmp_path):
    programs = ("convert", failing_simulate(tmp_path, "*[13579].py"))
    local_dir, state = new_run(tmp_path / "local", FAILING)
    evaluator = FileEvaluator(local_dir.individuals, FAILING, programs)
    execute(local_dir, FAILING, state, evaluator, show_progress=False)
    with open_cluster("local:2", show=False, programs=programs) as cluster:
        run_dir, state = new_run(tmp_path / "cluster", FAILING)
        summary = execute(run_dir, FAILING, state, show_progress=False, cluster=cluster)
    assert summary["failures"] == 4
    assert rows_without_timing(run_dir.path) == rows_without_timing(local_dir.path)
    log = run_dir.failures.read_text()
    assert log.count("simulate failed (exit 1)") == 4 and "made to fail" in log
    assert log == local_dir.failures.read_text()


@pytest.fixture(scope="module")
def longer_local_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("longer") / "run"
    gp_evolve(*LONGER, "--workers", "2", "--out", str(out))
    return out


@pytest.mark.slow  # a scheduler, two workers and two runs: about 30 s
def test_a_worker_killed_mid_run_costs_only_time(tmp_path, longer_local_run):
    out = tmp_path / "run"
    with DaskProcesses() as dask:
        victim = dask.worker(nanny=False)
        dask.worker(nanny=True)
        run = dask.start_evolve([*LONGER, "--out", str(out)], BIN)
        dask.kill_while_busy(victim, out / "evolution.csv", 6)
        stdout, stderr = run.communicate(timeout=300)
    assert run.returncode == 0, stderr
    assert_same_run(out, longer_local_run)  # every evaluation once, none lost or doubled


@pytest.mark.slow  # a scheduler, a worker, a run stopped and resumed locally: about 30 s
def test_a_scheduler_that_goes_away_stops_the_run_and_resume_goes_on_locally(
    tmp_path, longer_local_run
):
    out = tmp_path / "run"
    with DaskProcesses() as dask:
        dask.worker(nanny=True)
        dask.worker(nanny=True)
        run = dask.start_evolve([*LONGER, "--workers", "4", "--out", str(out)], BIN)
        dask.wait_for_rows(out / "evolution.csv", 12)
        dask.scheduler.kill()
        killed = time.monotonic()
        stdout, stderr = run.communicate(timeout=120)
        stopped = time.monotonic() - killed
    assert run.returncode == 1
    assert stopped < 10  # at once, not after the client's 20 s of reconnecting (it took 21 s)
    (error,) = stderr.strip().splitlines()  # --quiet: the error alone, no cluster line
    assert error.startswith(f"Error: lost the Dask scheduler at {dask.address}")
    assert f"gp evolve --resume {out} (on a cluster or locally)" in error
    gp_evolve("--resume", str(out), "--workers", "2")
    assert_same_run(out, longer_local_run)


@pytest.fixture(scope="module")
def one_worker():
    with open_cluster("local:1", show=False) as cluster:
        yield cluster


def test_a_task_that_raises_on_a_worker_is_an_error_saying_so(one_worker):
    assert one_worker.run(math.sqrt, 4.0, "sqrt", "a square root") == 2.0
    with pytest.raises(GPError, match="a worker could not run a square root: ValueError: math"):
        one_worker.run(math.sqrt, -1.0, "sqrt", "a square root")
    assert one_worker.run(math.sqrt, 9.0, "sqrt", "a square root") == 3.0  # the cluster goes on


@pytest.mark.slow  # four workers die and are restarted one after the other: about 5 s
def test_a_task_that_every_worker_dies_under_stops_with_a_message(one_worker):
    with pytest.raises(GPError, match="the deadly task was running on every worker that died"):
        one_worker.run(os._exit, 1, "exit", "the deadly task")


@pytest.mark.slow  # a local cluster, a run stopped by Ctrl-C and resumed: about 30 s
def test_ctrl_c_stops_a_local_cluster_run_at_once_and_resume_ends_as_uninterrupted(
    tmp_path, longer_local_run
):
    out = tmp_path / "run"
    command = [str(BIN / "gp"), "evolve", *LONGER, "--cluster", "local:2", "--out", str(out)]
    run = subprocess.Popen(  # a session of its own: Ctrl-C goes to its whole group, as a tty's
        command,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=as_at_a_terminal,
    )
    try:
        until(lambda: rows(out / "evolution.csv") >= 12, "12 rows")
        os.killpg(run.pid, signal.SIGINT)
        stdout, stderr = run.communicate(timeout=30)  # it hung when the workers took Ctrl-C too
    finally:  # a hung run must not outlive the test
        with contextlib.suppress(ProcessLookupError):
            os.killpg(run.pid, signal.SIGKILL)
    assert run.returncode == 1
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr
    last = stderr.strip().splitlines()[-1]
    assert last == f"Error: interrupted; go on with: {GP} evolve --resume {out}"
    gp_evolve("--resume", str(out), "--workers", "2")
    assert_same_run(out, longer_local_run)


def test_a_local_cluster_is_at_most_four_processes_a_core(monkeypatch):
    monkeypatch.setattr(cluster_module.os, "cpu_count", lambda: 2)
    assert parse_address("local:8").workers == 8
    with pytest.raises(GPError, match=r"N from 1 to 8 worker processes on this machine of 2 cores"):
        parse_address("local:9")


def test_a_dead_workers_scratch_folder_is_removed_and_a_live_ones_kept(tmp_path):
    from gp.cluster.worker import SCRATCH, _remove_orphaned_scratch

    gone = subprocess.Popen(["true"])  # a pid that has exited
    gone.wait()
    folders = {
        "dead": tmp_path / f"{SCRATCH}{gone.pid}-abc",
        "alive": tmp_path / f"{SCRATCH}{os.getpid()}-def",
        "other": tmp_path / f"{SCRATCH}notapid",
    }
    for folder in folders.values():
        folder.mkdir()
        (folder / "ind-000001.py").write_text("x\n")
    _remove_orphaned_scratch(tmp_path)
    assert {name for name, f in folders.items() if f.exists()} == {"alive", "other"}


@pytest.mark.slow  # a real scheduler with no worker, waited on for 2 s
def test_a_scheduler_without_workers_is_waited_on_saying_so_then_refused(monkeypatch, capsys):
    monkeypatch.setattr(cluster_module, "WORKER_SECONDS", 2.0)
    with (
        DaskProcesses() as dask,
        pytest.raises(GPError) as caught,
        open_cluster(dask.address, show=True),
    ):
        pass
    assert str(caught.value).startswith(f"the Dask scheduler at {dask.address} has no worker")
    waiting = f"waiting for a worker of the Dask scheduler at {dask.address} (up to 2 s)"
    assert waiting in capsys.readouterr().err
