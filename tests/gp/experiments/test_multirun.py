"""Many runs: seeds, sharing the workers, the aggregate of made-up runs, and a real one."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from gp.cli import main
from gp.experiments.multirun import evolve_args, plan_runs, run_seeds, share_workers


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
        (["--runs", "2", "--out", "."], "already exists"),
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


TINY = ["--population", "4", "--evaluations", "6", "--trials", "1", "--set", "time=8"]


def gp_multirun(*args):
    gp = Path(sys.executable).parent / "gp"
    done = subprocess.run([str(gp), "multirun", *args], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done


def test_a_small_multirun_through_the_real_programs(tmp_path):
    done = gp_multirun(
        "--runs", "2", *TINY, "--seed", "11", "--workers", "2", "--out", str(tmp_path)
    )
    last = done.stderr.splitlines()[-1]  # progress on stderr, the result on stdout
    assert last.startswith("multirun: 12/12 evaluations  2/2 runs finished  "), done.stderr
    summaries = [
        json.loads((tmp_path / d / "summary.json").read_text()) for d in ("run-000", "run-001")
    ]
    assert [s["seed"] for s in summaries] == [11, 12]
    best = min(summaries, key=lambda s: s["best_fitness"])
    assert (tmp_path / "best.sexpr").read_text().strip() == best["best_sexpr"]
    result = json.loads((tmp_path / "aggregate.json").read_text())
    assert result["best_of_run_fitness"]["min"] == best["best_fitness"]


@pytest.mark.slow
def test_a_resumed_multirun_redoes_a_lost_run_identically(tmp_path):
    gp_multirun("--runs", "2", *TINY, "--workers", "2", "--out", str(tmp_path))
    before = (tmp_path / "runs.csv").read_text()
    subprocess.run(["rm", "-r", str(tmp_path / "run-001"), str(tmp_path / "runs.csv")], check=True)
    gp_multirun("--resume", str(tmp_path), "--workers", "1")

    def untimed(text):
        return [line.rsplit(",", 2)[0] for line in text.splitlines()]  # drop wall_seconds

    assert untimed((tmp_path / "runs.csv").read_text()) == untimed(before)
