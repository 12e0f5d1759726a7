"""gp evolve on the command line: good and bad options, the run directory, refusals."""

import csv
import json
import os
import re
import shlex
import stat
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from click.testing import CliRunner

from gp.cli import main
from gp.cli.evolve_command import _default_out
from gp.evaluation.programs import command_name

BIN = Path(sys.executable).parent
TINY = ["--population", "4", "--evaluations", "8", "--trials", "1", "--set", "time=5.0000001"]


def gp(*args):
    return CliRunner().invoke(main, list(args))


def test_the_group_lists_evolve():
    result = gp("--help")
    assert result.exit_code == 0
    assert "evolve" in result.output


def test_evolve_help_lists_the_issues_options():
    result = gp("evolve", "--help")
    for option in ("--preset", "--params", "--population", "--evaluations", "--trials",
                   "--map", "--seed", "--workers", "--out", "--resume", "--force"):  # fmt: skip
        assert option in result.output


@pytest.mark.parametrize("command", ["evolve", "multirun", "coevolve"])
def test_help_says_what_workers_0_means(command):
    text = " ".join(gp(command, "--help").output.split())
    assert "--workers INTEGER RANGE Parallel evaluations (0, the default: one per core;" in text


@pytest.mark.parametrize(
    ("args", "exit_code", "message"),
    [
        (["--preset", "nope"], 2, "Invalid value for '--preset'"),
        (["--preset", "coevo-quick"], 2, "'coevo-quick' is a preset of gp coevolve: expected"),
        (["--population", "1"], 2, "Invalid value for '--population'"),
        (["--workers", "-1"], 2, "Invalid value for '--workers'"),
        (["--params", "missing.toml"], 2, "does not exist"),
        (["--set", "populaton=3"], 1, "Error: --set: unknown parameter 'populaton'"),
        (["--population", "50", "--evaluations", "10"], 1, "from the population (50) to"),
        (["--set", "primitive_set=T9"], 1, "unknown primitive set 'T9'"),
        (["--set", "seed=-1"], 1, "Error: bad parameters: seed: expected an integer from 0"),
        (["--set", "max_speed=-3"], 1, "max_speed: expected a finite number > 0 (or 0"),
        (["--set", "mutation_prob=0.1"], 1, "expected a sum of 1 (they are not rescaled)"),
        # issue 10: the flights used time 5 and 3 vehicles, params.toml said 20 and 20
        (
            ["--set", "time=20", "--set", "simulate_settings=time=5, vehicles=3"],
            1,
            "Error: bad parameters: simulate_settings: time is gp's own",
        ),
        (["--set", "simulate_settings=actuator_noise=0.1, actuator_noise=0"], 1, "name once"),
        (
            ["--set", "simulate_settings=sensor_nois=0.1"],
            1,
            "Error: simulate refuses the run's simulations: --set: unknown parameter 'sensor_nois'",
        ),
        # it was accepted and hung every evaluation
        (
            ["--set", "simulate_settings=dynamics=point-mass, physics_substeps=100000000"],
            1,
            "Error: simulate refuses the run's simulations: 3,200 steps of 100,000,000 "
            "integration steps each: expected at most 1,000,000,000",
        ),
    ],
)
@pytest.mark.default_cases(6)
def test_bad_options_are_refused_before_anything_runs(tmp_path, args, exit_code, message):
    result = gp("evolve", *args, "--out", str(tmp_path / "run"))
    assert result.exit_code == exit_code
    assert message in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "run").exists()


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """One tiny real run, shared by the tests that only read it or are refused."""
    out = tmp_path_factory.mktemp("cli") / "run"
    result = gp("evolve", *TINY, "--seed", "11", "--workers", "2", "--out", str(out), "--quiet")
    assert result.exit_code == 0, result.output
    assert "best fitness" in result.output
    assert "; 0 of 8 evaluations failed" in result.stdout
    assert "validated on 100 fresh trials: mean" in result.stdout
    return out


def test_a_tiny_run_writes_the_run_directory(finished):
    for name in ("params.toml", "evolution.csv", "best.sexpr", "best.py", "summary.json",
                 "fitness.png", "checkpoint.json", "champion.sexpr", "champion.py",
                 "champions.csv"):  # fmt: skip
        assert (finished / name).is_file(), name
    params = tomllib.loads((finished / "params.toml").read_text())
    assert (params["seed"], params["population"], params["time"]) == (11, 4, 5.0000001)
    summary = json.loads((finished / "summary.json").read_text())
    assert summary["evaluations"] == 8
    with open(finished / "evolution.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 8
    flown = {f"ind-{int(r['evaluation']):06d}.sexpr" for r in rows if r["flew"] == "1"}
    assert {p.name for p in (finished / "individuals").glob("ind-*.sexpr")} == flown
    assert len(flown) == 8 - summary["flights_saved"]  # a copy flies no trial, writes no file


def test_an_existing_run_directory_is_kept_unless_forced(finished):
    refused = gp("evolve", *TINY, "--out", str(finished), "--quiet")
    assert refused.exit_code == 1
    assert f"run directory {finished} already exists" in refused.output
    assert "--force" in refused.output
    assert (finished / "summary.json").is_file()


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_force_replaces_a_run_directory(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "params.toml").write_text("population = 4\n")
    (out / "old.txt").write_text("old")
    assert gp("evolve", *TINY, "--out", str(out), "--quiet", "--force").exit_code == 0
    assert not (out / "old.txt").exists()
    assert (out / "summary.json").is_file()


@pytest.mark.parametrize(
    ("target", "force", "message"),
    [
        ("folder", ["--force"], "--force will not remove {out}: it is not a run directory"),
        ("folder/precious.txt", ["--force"], "--out {out} is not a directory"),
        ("folder/precious.txt", [], "--out {out} is not a directory: choose another --out"),
    ],
)
@pytest.mark.default_cases(2)
def test_what_is_not_a_run_directory_is_refused_and_kept(tmp_path, target, force, message):
    (tmp_path / "folder").mkdir()
    (tmp_path / "folder" / "precious.txt").write_text("keep me")
    out = tmp_path / target
    result = gp("evolve", *TINY, "--out", str(out), *force, "--quiet")
    assert result.exit_code == 1
    assert message.format(out=out) in result.output
    assert "--resume" not in result.output
    assert (tmp_path / "folder" / "precious.txt").read_text() == "keep me"


@pytest.mark.parametrize(
    ("options", "expected"),
    [
        ({"preset": "quick"}, "runs/quick-5"),
        ({"params_file": Path("my/test.toml")}, "runs/test-5"),
        ({}, "runs/run-5"),
    ],
)
def test_the_default_run_directory_is_named_after_the_preset_and_seed(options, expected):
    assert _default_out(options, 5) == Path(expected)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--population", "5"], "cannot take --population"),
        (["--params", "RUN/params.toml"], "cannot take --params"),
        (["--out", "elsewhere"], "do not give --out too"),
    ],
)
def test_resume_refuses_options_that_would_change_the_run(finished, args, message):
    args = [a.replace("RUN", str(finished)) for a in args]
    result = gp("evolve", "--resume", str(finished), *args)
    assert result.exit_code == 1
    assert message in result.output


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_resume_of_a_finished_run_is_allowed_with_other_workers(finished):
    result = gp("evolve", "--resume", str(finished), "--workers", "1", "--quiet")
    assert result.exit_code == 0, result.output


def test_the_end_states_the_failures_and_the_validated_fitness(finished):
    summary = json.loads((finished / "summary.json").read_text())
    assert summary["failures"] == 0
    assert summary["validation_trials"] == 100 and summary["validated_std"] > 0
    assert summary["validated_min"] <= summary["validated_fitness"] <= summary["validated_max"]
    used = [int(line.split(",")[6]) for line in (finished / "evolution.csv").read_text()
            .splitlines()[1:]]  # fmt: skip
    fresh = range(summary["validation_seed"], summary["validation_seed"] + 100)
    assert not set(used) & set(fresh)  # trials = 1: each evaluation used its seed alone


def test_the_reproduce_line_works_as_printed_from_anywhere(finished, tmp_path):
    summary = json.loads((finished / "summary.json").read_text())
    args = shlex.split(summary["reproduce"])
    assert Path(args[0]).is_absolute() and Path(args[1]).is_absolute()
    assert args[args.index("--time") + 1] == "5.0000001"  # exactly params.toml's
    done = subprocess.run([*args, "--json"], capture_output=True, text=True, cwd=tmp_path)
    assert json.loads(done.stdout)["fitness"] == summary["best_fitness"]
    report = json.loads((finished / "individuals" / "ind-000000.json").read_text())
    assert report["config"]["time"] == 5.0000001  # what simulate was given


def test_dry_run_prints_the_resolved_parameters_and_writes_nothing(tmp_path):
    result = gp("evolve", "--preset", "quick", "--set", "time=80", "--dry-run",
                "--out", str(tmp_path / "run"))  # fmt: skip
    assert result.exit_code == 0, result.output
    params = tomllib.loads(result.stdout)
    assert (params["population"], params["time"], params["seed"]) == (50, 80.0, 4357)
    assert not (tmp_path / "run").exists()


def test_dry_run_of_a_resume_shows_the_extension(finished):
    result = gp("evolve", "--resume", str(finished), "--evaluations", "12", "--dry-run")
    assert result.exit_code == 0, result.output
    assert tomllib.loads(result.stdout)["evaluations"] == 12


def test_dry_run_of_a_resume_refuses_what_the_resume_refuses(finished):
    # fewer evaluations than the run has: the resume refuses them, so its dry run does
    run = gp("evolve", "--resume", str(finished), "--evaluations", "4")
    dry = gp("evolve", "--resume", str(finished), "--evaluations", "4", "--dry-run")
    assert run.exit_code == dry.exit_code == 1
    assert "expected at least the run's 8, got 4: a run is extended, never cut" in dry.stderr
    assert dry.stderr == run.stderr and dry.stdout == ""


def max_speed_line(text):
    return next(line for line in text.splitlines() if line.startswith("max_speed = "))


def test_dry_run_shows_the_max_speed_simulate_flies_not_0(finished):
    from simulator.config import SimConfig  # the default simulate takes, not one of gp's

    fresh = gp("evolve", *TINY, "--dry-run")
    assert fresh.exit_code == 0, fresh.output
    assert max_speed_line(fresh.stdout) == (
        f"max_speed = {SimConfig().max_speed!r}  # the simulator's default; 0.0 in params.toml"
    )
    assert tomllib.loads((finished / "params.toml").read_text())["max_speed"] == 0.0
    resumed = gp("evolve", "--resume", str(finished), "--dry-run")
    flown = json.loads((finished / "individuals" / "ind-000000.json").read_text())["config"]
    assert tomllib.loads(resumed.stdout)["max_speed"] == flown["max_speed"]  # what it flew


def test_dry_run_shows_a_given_max_speed_as_it_is():
    result = gp("evolve", *TINY, "--set", "max_speed=1.5", "--dry-run")
    assert max_speed_line(result.stdout) == "max_speed = 1.5"


def test_dry_run_says_what_0_means_when_simulate_cannot_say():
    from gp.cli.evolve_command import _flown_toml
    from gp.params import Params

    text = _flown_toml(Params(), {})  # simulate refused to describe (a resumed map gone, say)
    assert max_speed_line(text) == "max_speed = 0.0  # 0: the simulator's default"


def test_version():
    result = gp("--version")
    assert result.exit_code == 0 and "version" in result.stdout


def test_every_file_of_a_run_has_the_mode_the_umask_gives(finished):
    """Results written atomically were 0600 while the others were 0644 (issue 9)."""
    umask = os.umask(0)
    os.umask(umask)
    names = ("params.toml", "evolution.csv", "checkpoint.json", "summary.json", "best.sexpr",
             "best.py", "fitness.png", "individuals/ind-000000.sexpr",
             "individuals/ind-000000.py", "individuals/ind-000000.json")  # fmt: skip
    modes = {name: stat.S_IMODE((finished / name).stat().st_mode) for name in names}
    assert modes == dict.fromkeys(names, 0o666 & ~umask)


@pytest.mark.parametrize(("quiet", "told"), [((), True), (("--quiet",), False)])
@pytest.mark.default_cases(1)
def test_a_run_whose_simulate_must_compile_first_compiles_and_says_so(monkeypatch, quiet, told):
    # wherever stderr goes (here a capture, as a log): a line as it starts, one as it ends
    monkeypatch.setattr(
        "gp.evaluation.preflight._described", lambda text: {"kernels_compiled": False}
    )
    result = gp("evolve", *TINY, *quiet, "--evaluations", "4", "--out", "/nonexistent/run")
    assert ("gp: simulate compiles its kernels, once, before the first" in result.stderr) is told
    assert bool(re.search(r"gp: simulate's kernels compiled in \d+ s", result.stderr)) is told


def test_a_compile_that_fails_stops_the_run_before_it_starts(monkeypatch, tmp_path):
    from gp.evaluation.programs import Answer

    monkeypatch.setattr(
        "gp.evaluation.preflight._described", lambda text: {"kernels_compiled": False}
    )

    class Refusing:  # the compile's programs only: simulate's description stays real
        def __init__(self, *args):
            pass

        def run(self, args):
            return Answer(1, "", "Error: boom\n")

    monkeypatch.setattr("gp.evaluation.warm_up.ProcessPool", Refusing)
    result = gp("evolve", *TINY, "--evaluations", "4", "--out", str(tmp_path / "run"))
    assert result.exit_code == 1
    assert "convert failed while simulate compiled its kernels: boom" in result.stderr
    assert not (tmp_path / "run").exists()  # refused before the run directory is made


def test_simulate_s_description_is_read_or_set_aside():
    from gp.evaluation.preflight import _described

    assert _described('{"kernels_compiled": false}') == {"kernels_compiled": False}
    assert _described("not json") == {} and _described("[1]") == {}


@pytest.mark.parametrize("worst", ["1.0", "1e4"])
def test_a_worst_fitness_a_simulation_could_beat_is_refused(worst):
    # TINY flies 5 time units of the baseline: a trial's fitness stays below about 3e4
    result = gp("evolve", *TINY, "--set", f"worst_fitness={worst}", "--dry-run")
    assert result.exit_code == 1
    assert f"worst_fitness {float(worst):g}: expected a fitness above any" in result.stderr
    assert "at most" in result.stderr and "Traceback" not in result.output


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_the_champion_is_reported_and_none_is_said_when_there_is_no_validation(tmp_path, finished):
    result = gp("evolve", "--resume", str(finished), "--workers", "1")
    summary = json.loads((finished / "summary.json").read_text())
    assert f"mean {summary['champion_fitness']:.6g} on the same 100 trials" in result.stdout
    assert summary["champion_rank"] >= 1 and summary["champion_fitness_trials"] == 100
    out = tmp_path / "unvalidated"
    result = gp("evolve", *TINY, "--set", "validation_trials=0", "--out", str(out), "--quiet")
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["champion_fitness"] is None and not (out / "champion.py").exists()
    assert "no champion: validation_trials = 0" in result.stdout


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_finished_run_names_its_files_and_the_commands_to_go_on_with(tmp_path):
    out = tmp_path / "run"
    result = gp("evolve", *TINY, "--set", "validation_trials=3", "--out", str(out))
    assert result.exit_code == 0, result.output
    luck = re.search(r"in the run the best flew \S+ on 1 trials, on 3 fresh trials", result.stdout)
    assert luck, result.stdout  # why the two figures differ: a result, on stdout
    lines = result.stderr.splitlines()
    wrote = next(line for line in lines if line.startswith(f"wrote in {out}: "))
    named = wrote.removeprefix(f"wrote in {out}: ").split(";")[0].split(", ")
    assert {"evolution.csv", "best.sexpr", "summary.json"} <= set(named)
    assert all((out / name).is_file() for name in named)
    commands = lines[lines.index("next:") + 1 :]
    firsts = [shlex.split(c)[:2] for c in commands]
    gp_, simulate = command_name("gp"), command_name("simulate")
    assert firsts == [[gp_, "report"], [simulate, str(out / "champion.py")], [gp_, "compare"]]
    picture = shlex.split(commands[1])  # the printed command runs as printed, from here
    done = subprocess.run(picture, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (out / "champion.png").stat().st_size > 0


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_quiet_run_ends_with_its_results_only(tmp_path):
    out = str(tmp_path / "run")
    result = gp("evolve", *TINY, "--set", "validation_trials=0", "--quiet", "--out", out)
    assert result.exit_code == 0 and result.stdout.startswith("best fitness ")
    assert "next:" not in result.stderr and "wrote in" not in result.stderr
