"""gp coevolve on a real Dask cluster (a scheduler and workers on 127.0.0.1): the run
directory is the local run's, byte for byte, whatever the workers, failures included."""

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from gp.cluster.client import open_cluster
from gp.evaluation.encounters import FileEncounters
from gp.params import Params
from gp.run.coevolve import execute, new_run
from gp.run.rundir import TIMING_COLUMNS
from tests.gp.dask_processes import DaskProcesses

BIN = Path(sys.executable).parent
# a real run of seconds: populations of 4, 12 evaluations, 3 opponents each, short flights
TINY = ["--preset", "coevo-quick", "--set", "population=4", "--set", "evaluations=12", "--set",
        "opponent_k=1", "--set", "hall_of_fame=1", "--set", "champion_trials=1", "--set",
        "time=5.0000001"]  # fmt: skip
WALL = ("sim_seconds", "eval_seconds", "elapsed", "seconds")  # the checkpoint's and summary's


def gp_coevolve(*args):
    done = subprocess.run(
        [str(BIN / "gp"), "coevolve", *args], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    return done


def without_wall_times(value):
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if k not in WALL}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


def csv_without_timing(data):
    rows = list(csv.reader(io.StringIO(data.decode())))
    keep = [i for i, name in enumerate(rows[0]) if name not in TIMING_COLUMNS]
    return [[row[i] for i in keep] for row in rows]


def run_files(run):
    """Every file of the run directory as bytes, the directory's own path written as RUN;
    only what holds wall-clock figures (or the workers in flight) is read without them."""
    files = {}
    for path in sorted(p for p in run.rglob("*") if p.is_file()):
        name = str(path.relative_to(run))
        data = path.read_bytes().replace(str(run).encode(), b"RUN")
        if name.endswith("evolution.csv"):
            files[name] = csv_without_timing(data)
        elif name in ("checkpoint.json", "summary.json"):
            files[name] = without_wall_times(json.loads(data))
        elif name == "params.toml":  # workers: evaluations in flight, a speed-only parameter
            files[name] = [line for line in data.splitlines() if not line.startswith(b"workers")]
        else:
            files[name] = data
    return files


def assert_same_directory(run, local):
    mine, theirs = run_files(run), run_files(local)
    assert sorted(mine) == sorted(theirs)
    differ = [name for name in theirs if mine[name] != theirs[name]]
    assert differ == []


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "run"
    gp_coevolve(*TINY, "--workers", "2", "--out", str(out), "--quiet")
    return out


@pytest.mark.slow  # a scheduler, workers and a run for each, beside a local run: about 45 s
@pytest.mark.parametrize(("workers", "in_flight"), [(1, []), (2, ["--workers", "1"])])
def test_a_cluster_run_is_the_local_run_byte_for_byte(tmp_path, local_run, workers, in_flight):
    out = tmp_path / "run"  # the local run's name too: fitness.png's title holds it
    with DaskProcesses() as dask:
        for _ in range(workers):
            dask.worker(nanny=True)
        done = gp_coevolve(*TINY, *in_flight, "--cluster", dask.address, "--out", str(out))
    assert f"dask cluster {dask.address}: {workers} workers, {workers} threads" in done.stderr
    assert "12/12 evaluations" in done.stderr  # progress, as gp evolve shows it
    assert "raiders: champion of generation" in done.stdout
    assert (out / "raiders" / "encounters" / "e000005" / "ind-000002.json").is_file()
    assert_same_directory(out, local_run)
    report = json.loads((out / "master" / "ind-000000.json").read_text())
    assert report["controller"] == str(out / "master" / "ind-000000.py")  # not the worker's


def failing_simulate(folder, pattern):
    """A simulate that fails, naming the module, for modules whose path matches ``pattern``."""
    script = folder / "simulate"
    script.write_text(
        f'#!/bin/sh\ncase "$1" in {pattern}) echo "Error: made to fail: $1" >&2; exit 1;; esac\n'
        f'exec {BIN / "simulate"} "$@"\n'
    )
    script.chmod(0o755)
    return str(script)


FAILING = Params(primitive_set="guard", map="guard", time=5.0000001, vehicles=20, roles=(10, 10),
                 population=4, evaluations=12, trials=1, breed_ahead=1, opponent_k=1,
                 hall_of_fame=1, champion_trials=1, workers=2, pipeline="process")  # fmt: skip


@pytest.mark.slow  # a local cluster and a local run, hall encounters failing: 123 s at load 10
def test_an_encounter_that_fails_on_a_worker_fails_its_own_individual_as_locally(tmp_path):
    programs = ("convert", failing_simulate(tmp_path, "*ind-000002.py"))  # every 3rd opponent
    local_dir, state = new_run(tmp_path / "local" / "run", FAILING)
    encounters = FileEncounters(local_dir.path, FAILING, programs)
    execute(local_dir, FAILING, state, encounters, show_progress=False)
    with open_cluster("local:2", show=False, programs=programs) as cluster:
        run_dir, state = new_run(tmp_path / "cluster" / "run", FAILING)
        summary = execute(run_dir, FAILING, state, show_progress=False, cluster=cluster)
    assert_same_directory(run_dir.path, local_dir.path)
    for side in ("raiders", "guards"):  # each logs its own: the member that met a hall one
        log = (run_dir.path / side / "failures.log").read_text()
        assert "encounter 2 (against the hall" in log and "made to fail" in log
        assert str(run_dir.path / side / "encounters") in log  # the worker's folder made local
        assert summary["sides"][side]["failures"] == log.count("simulate failed (exit 1)")
        assert 0 < summary["sides"][side]["failures"] < summary["sides"][side]["evaluations"]
