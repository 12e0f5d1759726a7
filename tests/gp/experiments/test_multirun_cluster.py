"""gp multirun on a Dask cluster: its runs share the cluster's workers, and each is the run
gp evolve makes alone with its seed."""

import subprocess
import sys
from pathlib import Path

import pytest

from gp.evaluation.programs import command_name
from gp.experiments.multirun import evolve_args, share_workers
from gp.experiments.multirun_plan import plan_runs
from tests.gp.cluster.test_client import SMALL, assert_same_run, gp_evolve
from tests.gp.dask_processes import DaskProcesses

GP = command_name("gp")  # as the programs print it (.venv/bin/gp, not activated)

BIN = Path(sys.executable).parent


@pytest.mark.parametrize(("workers", "runs", "expected"), [(4, 10, (4, 4)), (8, 2, (2, 8))])
def test_on_a_cluster_every_run_may_use_all_the_workers(workers, runs, expected):
    assert share_workers(workers, runs, cluster=True) == expected


def test_the_runs_are_evolved_on_the_multiruns_scheduler(tmp_path):
    new, started = plan_runs(tmp_path, 100, 2)
    started.path.mkdir()
    for run in (new, started):
        args = evolve_args(run, tmp_path / "params.toml", 3, "tcp://127.0.0.1:8786")
        assert args[-2:] == ["--cluster", "tcp://127.0.0.1:8786"]
    assert "--cluster" not in evolve_args(new, tmp_path / "params.toml", 3)


@pytest.mark.slow  # two local runs, and a multirun of two runs on a local cluster: about 25 s
def test_a_multirun_on_a_local_cluster_makes_the_runs_gp_evolve_makes(tmp_path):
    out = tmp_path / "multi"
    command = [str(BIN / "gp"), "multirun", "--runs", "2", *SMALL, "--cluster", "local:2"]
    done = subprocess.run([*command, "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "dask cluster tcp://127.0.0.1:" in done.stderr
    for r, seed in enumerate((4357, 4358)):
        alone = tmp_path / f"alone-{r}"
        gp_evolve(*SMALL, "--seed", str(seed), "--workers", "2", "--out", str(alone))
        assert_same_run(out / f"run-{r:03d}", alone)
        assert "dask cluster" not in (out / "logs" / f"run-{r:03d}.log").read_text()  # --quiet


@pytest.mark.slow  # a scheduler, a worker, two runs stopped and resumed locally: about 40 s
def test_a_lost_scheduler_stops_the_multirun_saying_how_to_go_on(tmp_path):
    out = tmp_path / "multi"
    longer = ["--population", "6", "--evaluations", "60", "--trials", "1", "--set", "time=8",
              "--set", "validation_trials=0"]  # fmt: skip
    with DaskProcesses() as dask:
        dask.worker(nanny=True, threads=2)
        command = [str(BIN / "gp"), "multirun", "--runs", "2", *longer, "--out", str(out),
                   "--cluster", dask.address, "--quiet"]  # fmt: skip
        process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True)  # fmt: skip
        dask.processes.append(process)
        dask.wait_for_rows(out / "run-000" / "evolution.csv", 8)
        dask.scheduler.kill()
        _, stderr = process.communicate(timeout=120)
    assert process.returncode == 1
    assert stderr.splitlines()[-1].startswith(
        f"Error: the runs stopped: lost the Dask scheduler at {dask.address}"
    ), stderr
    assert stderr.rstrip().endswith(f"; go on with: {GP} multirun --resume {out}")
    resumed = subprocess.run([str(BIN / "gp"), "multirun", "--resume", str(out), "--quiet"],
                             capture_output=True, text=True, timeout=300)  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr
    log = (out / "logs" / "run-000.log").read_text()
    assert log.count("\n--- ") + log.startswith("--- ") == 2  # both attempts kept
    assert "lost the Dask scheduler" in log
