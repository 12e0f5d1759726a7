"""gp coevolve on the command line: refusals before anything flies, and a real run."""

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from gp.cli import coevolve_command, main
from gp.params import preset_names
from gp.run.master import COLUMNS
from gp.run.rundir import TIMING_COLUMNS

QUICK = ["--preset", "coevo-quick"]
# a real run of seconds: populations of 4, 12 evaluations, short flights
TINY = [*QUICK, "--set", "population=4", "--set", "evaluations=12", "--set", "opponent_k=1",
        "--set", "hall_of_fame=1", "--set", "champion_trials=1", "--set", "time=5.0000001",
        "--workers", "2"]  # fmt: skip


def gp(*args):
    return CliRunner().invoke(main, list(args))


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        (["opponents=round-robin"],
         "opponents: expected 'elite+random' or 'elite' or 'random', got 'round-robin'"),
        (["opponent_k=21"],
         "opponent_k: expected an integer from 0 to the other population's size (20), got 21"),
        (["opponent_k=-1"], "opponent_k: expected an integer from 0 to"),
        (["opponents=random", "opponent_k=0"], "opponent_k: expected an integer from 1 to"),
        (["hall_of_fame=-1"], "hall_of_fame: expected an integer from 0"),
        (["roles=20,0"], "roles: expected vehicle counts ≥ 1, one per tree, got [20, 0]"),
        (["roles=20"], "roles: a coevolution flies a guard map's two teams, raiders against "
                       "guards: expected two counts, raiders then guards (e.g. 10,10 on the map "
                       "guard, as --preset coevo-quick has), got [20]"),
        (["evaluations=30"], "evaluations: expected at least both initial populations "
                             "(2 × 20 = 40), got 30"),
        # below a run of one swarm's bound too: coevolution's is told, the real one
        (["evaluations=10"], "Error: bad parameters for gp coevolve: evaluations: expected at "
                             "least both initial populations (2 × 20 = 40), got 10"),
        (["breed_ahead=4"], "breed_ahead: coevolution expects 1"),
        (["primitive_set=T0", "map=baseline"],
         'map baseline: coevolution flies raiders against guards: expected a map of [mission] '
         'kind = "guard" (e.g. --map guard), got one of targets'),
    ],
)  # fmt: skip
def test_bad_settings_are_refused_before_anything_flies(tmp_path, settings, message):
    out = tmp_path / "run"
    sets = [arg for setting in settings for arg in ("--set", setting)]
    result = gp("coevolve", *QUICK, *sets, "--out", str(out))
    assert result.exit_code == 1, result.output
    assert message in result.output
    assert "Traceback" not in result.output
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "exit_code", "message"),
    [
        # a run of one swarm's preset, or none: its single swarm has no two teams
        (["--preset", "quick"], 2, "Invalid value for '--preset': 'quick' is a preset of gp "
                                   "evolve and gp multirun: expected one of coevo-quick"),
        ([], 1, "Error: bad parameters for gp coevolve: roles: a coevolution flies a guard "
                "map's two teams, raiders against guards: expected two counts, raiders then "
                "guards (e.g. 10,10 on the map guard, as --preset coevo-quick has), got none"),
        ([*QUICK, "--evaluations", "10"], 1, "evaluations: expected at least both initial "
                                             "populations (2 × 20 = 40), got 10"),
        # a parameter file's out of range value is judged once the options are applied
        ([*QUICK, "--params", "P", "--evaluations", "40"], 0, ""),
    ],
)  # fmt: skip
def test_options_are_judged_as_a_coevolution(tmp_path, monkeypatch, args, exit_code, message):
    (tmp_path / "P").write_text("evaluations = 10\n")
    monkeypatch.setattr(coevolve_command, "new_run", _stop)
    monkeypatch.chdir(tmp_path)
    result = gp("coevolve", *args, "--out", "run")
    assert result.exit_code == exit_code, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not (tmp_path / "run").exists()


def _stop(path, params, force):
    """Instead of a run: the parameters were accepted."""
    raise SystemExit(0)


@pytest.mark.parametrize(
    ("command", "coevolution"), [("coevolve", True), ("evolve", False), ("multirun", False)]
)
def test_each_command_offers_only_the_presets_it_takes(command, coevolution):
    found = main.get_command(click.Context(main), command)
    (preset,) = [p for p in found.params if p.name == "preset"]
    assert list(preset.type.choices) == preset_names(coevolution)
    assert ("coevo-quick" in preset.type.choices) == coevolution
    assert ("quick" in preset.type.choices) != coevolution
    text = " ".join(gp(command, "--help").output.split())
    assert ("Each side's population size" in text) == coevolution  # its help, not evolve's


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("coevolve") / "run"
    result = gp("coevolve", *TINY, "--out", str(out), "--quiet")
    assert result.exit_code == 0, result.output
    return out, result.output


def test_a_tiny_run_writes_both_populations_champions_and_the_master_tournament(finished):
    out, output = finished
    for name in ("params.toml", "summary.json", "checkpoint.json", "champion.sexpr", "fitness.png",
                 "master.csv", "master.png", "ciao.csv", "ciao.png", "raiders/evolution.csv",
                 "guards/evolution.csv",
                 "raiders/champion.sexpr", "guards/champion.sexpr"):  # fmt: skip
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["sides"]["raiders"]["failures"] == 0
    assert summary["sides"]["guards"]["evaluations"] == 6
    assert summary["master_pairs"] == 4  # generations 0 and the end's, each side
    assert "raiders: champion of generation" in output
    assert "guards: champion of generation" in output


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_the_champions_fly_as_one_module_of_two_roles(finished, tmp_path):
    out, _ = finished
    with open(out / "master.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == COLUMNS and all(row["failure"] == "no" for row in rows)
    module = tmp_path / "champion.py"
    bin_dir = Path(sys.executable).parent
    subprocess.run([bin_dir / "convert", out / "champion.sexpr", "-o", module], check=True)
    flown = subprocess.run(
        [bin_dir / "simulate", module, "--map", "guard", "--set", "roles=10,10", "--trials",
         "1", "--time", "5", "--json"], check=True, capture_output=True, text=True,
    )  # fmt: skip
    assert len(json.loads(flown.stdout)["trials"][0]["teams"]) == 2


def rows_of(path):
    with open(path, newline="") as handle:
        return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS}
                for row in csv.DictReader(handle)]  # fmt: skip


@pytest.mark.slow  # a second real run, about 10 s
def test_the_same_seed_gives_the_same_run(finished, tmp_path):
    out, _ = finished
    again = tmp_path / "again"
    assert gp("coevolve", *TINY, "--out", str(again), "--quiet").exit_code == 0
    for side in ("raiders", "guards"):
        assert rows_of(again / side / "evolution.csv") == rows_of(out / side / "evolution.csv")
    for name in ("champion.sexpr", "master.csv", "params.toml"):
        assert (again / name).read_text() == (out / name).read_text()


@pytest.mark.slow  # a second real run, about 10 s
def test_a_resume_of_a_finished_run_ends_the_same(finished):
    out, _ = finished
    before = (out / "master.csv").read_text()
    result = gp("coevolve", "--resume", str(out), "--quiet", "--workers", "1")
    assert result.exit_code == 0, result.output
    assert (out / "master.csv").read_text() == before


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_resume_compiles_simulate_s_kernels_first_where_they_are_not_cached(
    finished, monkeypatch
):
    monkeypatch.setattr(
        "gp.evaluation.preflight._described", lambda text: {"kernels_compiled": False}
    )
    out, _ = finished
    result = gp("coevolve", "--resume", str(out), "--workers", "1")
    assert result.exit_code == 0, result.output
    assert "gp: simulate compiles its kernels, once, before the first" in result.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "opponent_k=2"], "--resume keeps the run's parameters in params.toml"),
        (["--out", "elsewhere"], "do not give --out too"),
    ],
)
def test_a_resume_refuses_what_would_change_the_run(finished, args, message):
    out, _ = finished
    result = gp("coevolve", "--resume", str(out), *args)
    assert result.exit_code == 1 and message in result.output


def test_the_group_lists_coevolve():
    assert "coevolve" in gp("--help").output


def test_report_of_a_coevolution_run_shows_both_sides_and_draws_their_curves(finished):
    out, _ = finished
    (out / "fitness.png").unlink()
    result = gp("report", str(out))
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == f"coevolution run {out}: finished"
    assert lines[1].startswith("raiders: evaluations 6 of 6 (generation 1), best ")
    assert lines[2].startswith("guards: evaluations 6 of 6 (generation 1), best ")
    assert "raiders' champion: generation" in result.output
    assert f"against ancestral opponents (CIAO): {out / 'ciao.png'}" in lines
    assert (out / "fitness.png").is_file()


@pytest.mark.parametrize("address", ["tcp:/x", "local:0", "udp://h:1", "tcp://h:99999"])
def test_a_mistyped_cluster_address_is_refused_before_any_work(
    tmp_path, monkeypatch, finished, address
):
    def work(*args, **kwargs):
        raise AssertionError("work began before the address was checked")

    for name in ("checked_params", "reopen_run", "new_run"):
        monkeypatch.setattr(coevolve_command, name, work)
    out, _ = finished
    before = (out / "checkpoint.json").read_bytes()
    new = tmp_path / "run"
    for args in (["coevolve", *TINY, "--out", str(new)], ["coevolve", "--resume", str(out)]):
        result = gp(*args, "--cluster", address)
        assert result.exit_code == 1, result.output
        (line,) = result.output.splitlines()  # one line: no traceback, no progress
        assert line == (
            "Error: --cluster: expected tcp://HOST:PORT (a running Dask scheduler) or local[:N] "
            f"(N from 1 to {4 * (os.cpu_count() or 1)} worker processes on this machine of "
            f"{os.cpu_count() or 1} cores), got {address!r}"
        )
    assert not new.exists() and (out / "checkpoint.json").read_bytes() == before
