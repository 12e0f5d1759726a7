"""Planning and running a comparison, with a stand-in simulate and the real programs."""

import csv
import json
import re
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gp.errors import GPError
from gp.evaluation.programs import Answer
from gp.experiments.compare import Comparison, Configuration, Contender, parse_chunk, run_chunks
from tests.gp.experiments.test_report import markdown_table, samples_from_trials_csv
from tests.gp.interrupt import as_at_a_terminal

HANDCODED = Contender("handcoded", "handcoded", "handcoded", max_speed=1.0)
EVOLVED = Contender("evolved", "/x/evolved.py", "evolved.sexpr")
BASELINE = Configuration("baseline-20", "baseline", 20, 160.0, 4, 115.58)
MAP3 = Configuration("map3-40", "map3", 40, 260.0, 6, 167.18)


def fake_simulate(args):
    """A simulate stand-in: each trial's numbers are a function of its seed and controller."""
    seed, count = int(args[args.index("--seed") + 1]), int(args[args.index("--trials") + 1])
    bias = len(args[0]) + int(args[args.index("--vehicles") + 1])
    trials = [
        {
            "seed": seed + k,
            "fitness": (seed + k) * 1.5 + bias,
            "targets_reached": (seed + k) % 7,
            "crashes": (seed + k) % 3,
            "center_dist": 1.0 * k,
            "target_dist": 2.0 * k,
            "crash_penalty": 0.0,
            "crashes_ground": (seed + k) % 3 > 1,
            "crashes_obstacle": 0,
            "crashes_vehicle": min((seed + k) % 3, 1),
            "mean_crash_time": 12.5 if (seed + k) % 3 else None,
        }
        for k in range(count)
    ]
    return Answer(0, json.dumps({"fitness": 0.0, "trials": trials}), "")


def test_plan_cuts_each_cell_into_fixed_chunks():
    chunks = Comparison((HANDCODED, EVOLVED), (BASELINE, MAP3), trials=25, seed=5).plan()
    assert len(chunks) == 2 * 2 * 3
    cell = [
        (c.first, c.count) for c in chunks if c.controller is EVOLVED and c.configuration is MAP3
    ]
    assert cell == [(0, 10), (10, 10), (20, 5)]


def test_chunk_args_give_the_seed_of_its_first_trial_and_the_controllers_max_speed():
    chunk = Comparison((HANDCODED,), (MAP3,), trials=25, seed=5).plan()[2]
    args = chunk.args(5)
    assert args[0] == "handcoded"
    pairs = dict(zip(args[1::2], args[2::2], strict=False))
    assert pairs["--seed"] == "25" and pairs["--trials"] == "5"
    assert (pairs["--map"], pairs["--vehicles"], pairs["--time"]) == ("map3", "40", "260.0")
    assert args[args.index("--max-speed") + 1] == "1.0"
    assert "--max-speed" not in Comparison((EVOLVED,), (MAP3,), 2, 5).plan()[0].args(5)


@pytest.mark.parametrize("workers", [1, 3])
def test_trials_do_not_depend_on_the_number_of_workers(workers):
    comparison = Comparison((HANDCODED, EVOLVED), (BASELINE, MAP3), trials=23, seed=100)
    trials = run_chunks(comparison.plan(), 100, fake_simulate, workers)
    serial = run_chunks(comparison.plan(), 100, fake_simulate, 1)
    assert trials == serial
    cell = [t for t in trials if t.controller == "evolved" and t.configuration == "map3-40"]
    assert [t.trial for t in cell] == list(range(23))
    assert [t.seed for t in cell] == [100 + k for k in range(23)]  # common random numbers


def test_progress_goes_to_the_given_stream(capsys):
    import sys

    comparison = Comparison((HANDCODED,), (BASELINE,), trials=20, seed=1)
    run_chunks(comparison.plan(), 1, fake_simulate, 2, sys.stderr)
    err = capsys.readouterr().err
    assert "compare: 20/20 trials  ? trials/s  left 0:00" in err  # no rate from an instant


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        (Answer(1, "", "Error: controller raised"), "exit 1.*controller raised"),
        (Answer(-1, "", "no answer", timed_out=True), "timed out"),
        (Answer(0, "not json", ""), "unexpected JSON"),
        (Answer(0, json.dumps({"trials": [{"seed": 99}]}), ""), "unexpected JSON.*seed 99"),
    ],
)
def test_a_failed_chunk_is_an_error_naming_the_cell(answer, message):
    chunk = Comparison((EVOLVED,), (BASELINE,), trials=1, seed=3).plan()[0]
    with pytest.raises(GPError, match=f"evolved on baseline-20.*{message}"):
        parse_chunk(chunk, 3, answer)


GUARD = Configuration("guard-20", "guard", 20, 60.0, 1, 40.0, mission="guard")
RAIDERS = {"team": "raiders", "fitness": 30000.5}
GUARDS = {"team": "guards", "fitness": 1200.25}


def guard_record(**extra):
    record = json.loads(fake_simulate(["x", "--seed", "3", "--trials", "1", "--vehicles", "20"])
                        .stdout)["trials"][0]  # fmt: skip
    return {**record, **extra}


@pytest.mark.parametrize(
    ("extra", "teams"),
    [
        ({}, (None, None, None, None)),  # not a guard mission: no teams
        ({"teams": [RAIDERS, GUARDS], "strikes": 2, "interceptions": 7},
         (30000.5, 1200.25, 2, 7)),
        ({"teams": [GUARDS, RAIDERS], "strikes": 0, "interceptions": 10},
         (30000.5, 1200.25, 0, 10)),  # each team by its name, not its place
    ],
)  # fmt: skip
def test_a_guard_trial_brings_each_team_s_fitness_its_strikes_and_interceptions(extra, teams):
    chunk = Comparison((EVOLVED,), (GUARD,), trials=1, seed=3).plan()[0]
    answer = Answer(0, json.dumps({"trials": [guard_record(**extra)]}), "")
    trial = parse_chunk(chunk, 3, answer)[0]
    assert (trial.raiders_fitness, trial.guards_fitness, trial.strikes, trial.interceptions) == (
        teams
    )


@pytest.mark.parametrize(
    "extra",
    [
        {"teams": [RAIDERS, {**GUARDS, "team": "hunters"}], "strikes": 1, "interceptions": 1},
        {"teams": [RAIDERS, GUARDS], "interceptions": 1},  # no strikes
    ],
)
def test_a_guard_trial_of_other_teams_is_unexpected_json(extra):
    chunk = Comparison((EVOLVED,), (GUARD,), trials=1, seed=3).plan()[0]
    answer = Answer(0, json.dumps({"trials": [guard_record(**extra)]}), "")
    with pytest.raises(GPError, match="evolved on guard-20.*unexpected JSON"):
        parse_chunk(chunk, 3, answer)


TWO_TREES = "Tree 0:\ngetTargetPosition\nTree 1:\n(vSub getTargetPosition unitVector)\n"


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_controller_of_two_trees_flies_its_roles(tmp_path):
    (tmp_path / "two.sexpr").write_text(TWO_TREES)
    out = tmp_path / "out"
    args = [str(tmp_path / "two.sexpr"), "handcoded", "--roles", "two=3,2"]
    result = run_cli([*args, "--config", "baseline:5:5", "--trials", "2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "| two | `" in (out / "report.md").read_text()
    assert "| 3/2 |" in (out / "report.md").read_text()
    assert "def control(s, role):" in (out / "controllers" / "two.py").read_text()


@pytest.mark.slow  # two real comparisons: about 10 s
def test_missions_are_compared_with_their_fuel_and_completion_time(tmp_path):
    """Issue 21: a recon map (no targets: no normalised fitness, no share of targets) beside
    a tracking map, the hand-coded controllers of each; the new measures are reported."""
    out = tmp_path / "out"
    args = ["handcoded-recon", "handcoded-unit-recon", "--config", "recon-square:6:10"]
    result = run_cli([*args, "--trials", "2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    report = (out / "report.md").read_text()
    assert "### fuel Σ‖a‖·dt" in report and "### completion time" in report
    assert "### share of cells seen" in report and "### unseen U" in report
    assert "| handcoded-recon | — |" in report  # no targets to normalise by
    with open(out / "trials.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert all(float(r["fuel"]) > 0 and float(r["completion_time"]) <= 10 for r in rows)
    result = run_cli(["handcoded", "--config", "tracking-circle:6:10", "--trials", "2",
                      "--out", str(tmp_path / "track")])  # fmt: skip
    assert result.exit_code == 0, result.output
    report = (tmp_path / "track" / "report.md").read_text()
    assert "### share of the time within the target radius" in report
    assert "### share of cells seen" not in report


def run_cli(args):
    from click.testing import CliRunner

    from gp.cli import main

    return CliRunner().invoke(main, ["compare", *args])


@pytest.mark.parametrize(
    ("files", "args", "message"),
    [
        ({}, ["missing.sexpr"], "Error: controller missing.sexpr: no such file"),
        (
            {"bad.sexpr": "(vAdd unitVector)"},
            ["bad.sexpr"],
            "Error: controller bad.sexpr: convert failed: .*vAdd takes 2 arguments",
        ),
        ({"a.py": ""}, ["a.py", "--max-speed", "a=fast"], "Error: --max-speed: expected"),
        ({"a.py": ""}, ["a.py", "--max-speed", "a=inf"], "Error: --max-speed: expected"),
        # issue 8, item 14: a key naming no controller was ignored silently
        (
            {"a.py": ""},
            ["a.py", "--max-speed", "bogus=1.0"],
            "Error: --max-speed bogus=1: 'bogus' names no controller of this comparison; "
            "expected one of a.py or a label \\(a\\)",
        ),
        # issue 9, item 3: an existing --out was written into, mixing old and new results
        (
            {"a.py": "", "out/old.txt": ""},
            ["a.py"],
            "Error: comparison directory out already exists: "
            "choose another --out or --force to replace it",
        ),
        (
            {"a.py": "", "out/old.txt": ""},
            ["a.py", "--force"],
            "Error: --force will not remove out: it is not a comparison",
        ),
        ({"a.py": ""}, ["a.py", "--configs", "x.toml"], "Error: give a configurations file"),
        ({"a.py": ""}, ["a.py"], "Error: simulate failed for a on baseline-5-5 .*control"),
        # issue 22: a controller of several trees needs its roles
        ({"two.sexpr": TWO_TREES}, ["two.sexpr"], "Error: controller two.sexpr: 2 trees, .*"
         "expected --roles two.sexpr=N,N,... with 2 vehicle counts"),
        ({"a.py": ""}, ["a.py", "--roles", "a=3;2"], "Error: --roles: expected CONTROLLER=N,N"),
        ({"a.py": ""}, ["a.py", "--roles", "a=3,0"], "Error: --roles: expected CONTROLLER=N,N"),
        ({"a.py": ""}, ["a.py", "--roles", "b=3,2"], "Error: --roles b=3,2: 'b' names no"),
        (  # issue 36: found before flying, not by the first chunk's simulate
            {"two.sexpr": TWO_TREES},
            ["two.sexpr", "--roles", "two=3,3"],
            "^Error: controller two on baseline-5-5: config roles: expected counts "
            "that sum to the swarm's 5 vehicles, got 3, 3",
        ),
    ],
)  # fmt: skip
@pytest.mark.default_cases(5)
def test_cli_refuses_bad_input_with_exit_1_and_a_message(
    tmp_path, monkeypatch, files, args, message
):
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(exist_ok=True)
        (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    result = run_cli([*args, "--config", "baseline:5:5", "--trials", "2", "--out", "out"])
    assert result.exit_code == 1
    assert re.search(message, result.output), result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "out" / "old.txt").exists() or "out/old.txt" in files
    assert not (tmp_path / "out" / ".comparison").exists() or "out/old.txt" not in files


GP = str(Path(sys.executable).parent / "gp")
SMALL = ["--config", "baseline:3:2", "--trials", "2", "--workers", "1", "--out", "out"]
LONG = ["handcoded", "--config", "baseline:20:160", "--trials", "100", "--workers", "1"]


def interrupted(cwd):
    """A comparison stopped by Ctrl-C once it is flying (its controllers kept)."""
    process = subprocess.Popen([GP, "compare", *LONG, "--out", "out"], cwd=cwd, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               preexec_fn=as_at_a_terminal)  # fmt: skip
    deadline = time.monotonic() + 60
    while not (cwd / "out" / "controllers").is_dir() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    process.send_signal(signal.SIGINT)
    process.communicate(timeout=60)
    assert process.returncode != 0


# issue 10: a failed or interrupted comparison left an --out that blocked --force
@pytest.mark.parametrize(
    ("files", "args", "half_made"),
    [
        ({}, ["nosuch.sexpr", *SMALL], False),
        ({"bad.sexpr": "(vAdd unitVector)"}, ["bad.sexpr", *SMALL], False),
        ({}, ["handcoded", "--cluster", "bogus", *SMALL], False),
        ({}, ["handcoded", "--config", "nomap", "--out", "out"], False),
        # issue 36: simulate refused these at the first chunk, leaving a half-made --out
        ({}, ["handcoded", "--roles", "handcoded=2,2", *SMALL], False),
        ({}, ["handcoded", "--max-speed", "handcoded=0.5", *SMALL], False),
        # the two that fly before they fail: about 12 s each
        pytest.param(
            {"exits.py": "import sys\nsys.exit(3)\n"},
            ["exits.py", *SMALL],
            True,
            marks=pytest.mark.slow,
        ),
        pytest.param({}, None, True, marks=pytest.mark.slow),  # Ctrl-C
    ],
)
@pytest.mark.default_cases(1)
def test_a_failed_comparison_leaves_nothing_or_what_force_replaces(
    tmp_path, files, args, half_made
):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    if args is None:
        interrupted(tmp_path)
    else:
        failed = subprocess.run([GP, "compare", *args], cwd=tmp_path, capture_output=True)
        assert failed.returncode == 1
    out = tmp_path / "out"
    if not half_made:  # a user error found before any work
        assert not out.exists()
        return
    assert (out / ".comparison").is_file() and (out / "controllers").is_dir()
    again = [GP, "compare", "handcoded", *SMALL]
    refused = subprocess.run(again, cwd=tmp_path, capture_output=True, text=True)
    assert refused.returncode == 1 and "already exists" in refused.stderr
    done = subprocess.run([*again, "--force"], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (out / "report.md").is_file()
    assert sorted(p.name for p in (out / "controllers").iterdir()) == []  # the old ones gone


@pytest.mark.parametrize(
    "args", [["--trials", str(10**18)], ["--workers", "100000"], ["--timeout", "inf"]]
)
def test_sizes_beyond_the_machine_are_usage_errors(args):
    result = run_cli(["handcoded", *args])  # --trials 10**18 planned 10**17 chunks in memory
    assert result.exit_code == 2 and "Invalid value" in result.output


def test_cli_refuses_a_missing_configurations_file(tmp_path):
    result = run_cli(["handcoded", "--configs", str(tmp_path / "nope.toml")])
    assert result.exit_code == 1
    assert "Error: configurations " in result.output and "no such file" in result.output


def gp_compare(out, *extra):
    gp = Path(sys.executable).parent / "gp"
    args = [
        str(gp),
        "compare",
        "handcoded",
        "examples/appendix-d.sexpr",
        "--label",
        "hand",
        "--label",
        "appendix-d",
    ]
    args += ["--config", "baseline:6:15", "--trials", "12", "--seed", "40", "--out", str(out)]
    done = subprocess.run([*args, *extra], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done


@pytest.mark.slow  # two real comparisons through convert and simulate: about 18 s
def test_end_to_end_through_the_real_programs_is_deterministic(tmp_path):
    gp_compare(tmp_path / "a", "--workers", "2")
    gp_compare(tmp_path / "b", "--workers", "1")
    a_files = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*"))
    assert Path("report.md") in a_files and Path("controllers/appendix-d.py") in a_files
    for name in a_files:
        if name != Path("timing.json") and (tmp_path / "a" / name).is_file():
            assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    # Trial k is simulate's trial with seed 40 + k, alone (contract 2).
    with open(tmp_path / "a" / "trials.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["seed"] for r in rows if r["controller"] == "hand"] == [
        str(40 + k) for k in range(12)
    ]
    simulate = Path(sys.executable).parent / "simulate"
    args = [str(simulate), str(tmp_path / "a" / "controllers" / "appendix-d.py")]
    args += ["--map", "baseline", "--vehicles", "6", "--time", "15", "--seed", "51", "--json"]
    alone = json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)
    last = next(r for r in rows if r["controller"] == "appendix-d" and r["trial"] == "11")
    assert float(last["fitness"]) == alone["trials"][0]["fitness"]
    # The report's statistics are those of its trials.csv.
    cells = samples_from_trials_csv(tmp_path / "a")
    text = (tmp_path / "a" / "report.md").read_text()
    table = markdown_table(text, "### targets reached", after="## Descriptive statistics")
    for _, controller, mean, median, low, high, variance, std in table:
        values = cells[controller, "baseline-6-15"]["targets_reached"]
        assert (mean, median) == (
            f"{statistics.fmean(values):.2f}",
            f"{statistics.median(values):.2f}",
        )
        assert (low, high) == (f"{min(values):.2f}", f"{max(values):.2f}")
        assert (variance, std) == (
            f"{statistics.variance(values):.2f}",
            f"{statistics.stdev(values):.2f}",
        )
