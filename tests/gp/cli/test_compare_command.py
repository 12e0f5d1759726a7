"""gp compare of run directories: each flies its champion when it has one, and says so."""

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from gp.cli import main

APPENDIX_D = Path(__file__).parents[3] / "examples" / "appendix-d.sexpr"


def make_run(path: Path, champion: bool) -> None:
    path.mkdir()
    (path / "params.toml").write_text("")
    (path / "best.sexpr").write_text("getTargetPosition\n")
    if champion:
        shutil.copy(APPENDIX_D, path / "champion.sexpr")


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_run_directories_fly_their_champion_else_their_best_and_say_which(tmp_path, monkeypatch):
    make_run(tmp_path / "new", champion=True)
    make_run(tmp_path / "old", champion=False)
    monkeypatch.chdir(tmp_path)
    args = ["compare", "new", "old", "new/best.sexpr", "--label", "new", "--label", "old"]
    args += ["--label", "new-best", "--config", "baseline:3:2", "--trials", "2"]
    result = CliRunner().invoke(main, [*args, "--workers", "1", "--out", "out"])
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines()[:3] == [
        "new flies the champion of the run new (its best of run: give new/best.sexpr)",
        "old flies the best of run of the run old",
        "new-best flies the best of run of the run new",
    ]
    report = (tmp_path / "out" / "report.md").read_text()
    assert "| new | `new` (champion) | default (2.0) |" in report
    assert "| old | `old` (best of run) | default (2.0) |" in report
    assert "| new-best | `new/best.sexpr` (best of run) | default (2.0) |" in report
    flown = {c: (tmp_path / "out" / "controllers" / f"{c}.py").read_text() for c in ("new", "old")}
    assert "vAdd" in flown["new"] and "vAdd" not in flown["old"]  # appendix D's, and not


TWO_TREES = "Tree 0:\n(vAdd getTargetPosition unitVector)\nTree 1:\ngetClosestEnemy\n"


def make_coevolution_run(path: Path, roles: str = "10, 10") -> Path:
    """A coevolution run directory as gp coevolve leaves it, for what gp compare reads."""
    for side in ("raiders", "guards"):
        (path / side).mkdir(parents=True)
    (path / "params.toml").write_text(f'map = "guard"\nroles = [{roles}]\n')
    (path / "champion.sexpr").write_text(TWO_TREES)
    return path


def compare(cwd: Path, *args: str):
    return CliRunner().invoke(main, ["compare", *args, "--workers", "1", "--out", "out"])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["coevo", "--team", "guards", "--config", "guard"],
         "Error: --team guards: expected --opponent CONTROLLER beside it (the opponent whose "
         "other team it flies against), got none"),
        (["coevo", "--opponent", "handcoded-guard", "--config", "baseline:3:2"],
         "Error: --opponent handcoded-guard: judges the teams of a guard mission; expected "
         "every configuration on a guard map (e.g. --config guard), got baseline-3-2 on map "
         "baseline (mission targets)"),
        (["coevo", "--opponent", "handcoded", "--config", "guard"],
         "Error: --opponent handcoded: expected a controller of the guard mission's 2 teams "
         "(ROLES = 2, or two trees: raiders, guards), got 1 role"),
        (["evolved", "--opponent", "handcoded-guard", "--config", "guard", "--team", "raiders"],
         "Error: controller evolved: a team is judged from a coevolution run directory (gp "
         "coevolve's: params.toml, raiders/, guards/ and champion.sexpr); got a run of one "
         "swarm (gp evolve's)"),
        (["coevo", "--opponent", "handcoded-guard", "--config", "guard", "--team", "red"],
         "Invalid value for '--team': 'red' is not one of 'raiders', 'guards', 'both'"),
    ],
)  # fmt: skip
def test_a_comparison_against_an_opponent_is_refused_before_anything_flies(
    tmp_path, monkeypatch, args, message
):
    make_coevolution_run(tmp_path / "coevo")
    make_run(tmp_path / "evolved", champion=True)
    monkeypatch.chdir(tmp_path)
    result = compare(tmp_path, *args)
    assert result.exit_code != 0
    assert message in result.output
    assert "Traceback" not in result.output and isinstance(result.exception, SystemExit)
    assert not (tmp_path / "out").exists()


def trial_rows(out: Path) -> dict[str, list[dict]]:
    with open(out / "trials.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {c: [r for r in rows if r["controller"] == c] for c in {r["controller"] for r in rows}}


def simulated(controller: str, trials: int, config: str, roles: str) -> list[dict]:
    """The trials simulate itself gives ``controller`` as gp compare's chunk asks them."""
    _, vehicles, time = config.split(":")
    done = subprocess.run(
        [str(Path(sys.executable).parent / "simulate"), controller, "--map", "guard",
         "--trials", str(trials), "--seed", "0", "--vehicles", vehicles, "--time", time,
         "--set", f"roles={roles}", "--json"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    return json.loads(done.stdout)["trials"]


def judged_by_team(
    tmp_path: Path, run: Path, trials: int, config: str, roles: str, checked: tuple[str, ...]
) -> str:
    """gp compare RUN --opponent handcoded-guard: a row per team and the opponent's, each
    trial's team figures (of the ``checked`` rows) those simulate gives the very module
    kept in controllers/."""
    before = sorted(p.name for p in run.iterdir())
    result = compare(tmp_path, str(run), "--opponent", "handcoded-guard", "--config", config,
                     "--trials", str(trials))  # fmt: skip
    assert result.exit_code == 0, result.output
    out = tmp_path / "out"
    rows = trial_rows(out)
    name = run.name
    assert sorted(rows) == sorted([f"{name}-raiders", f"{name}-guards", "handcoded-guard"])
    kept = sorted(p.name for p in (out / "controllers").iterdir())
    assert kept == sorted([f"{name}.py", f"{name}-raiders.py", f"{name}-guards.py"])
    assert sorted(p.name for p in run.iterdir()) == before  # nothing written in the run
    for label in checked:
        controller = "handcoded-guard" if label == "handcoded-guard" else str(
            out / "controllers" / f"{name}-{label}.py")  # fmt: skip
        expected = simulated(controller, trials, config, roles)
        got = rows[label if label == "handcoded-guard" else f"{name}-{label}"]
        assert [r["raiders_fitness"] for r in got] == [
            repr(t["teams"][0]["fitness"]) for t in expected
        ]
        assert [r["guards_fitness"] for r in got] == [
            repr(t["teams"][1]["fitness"]) for t in expected
        ]
        assert [r["strikes"] for r in got] == [str(t["strikes"]) for t in expected]
        assert [r["interceptions"] for r in got] == [str(t["interceptions"]) for t in expected]
    report = (out / "report.md").read_text()
    assert "## Teams (guard missions)" in report and "### guards' fitness F_B" in report
    shown = roles.replace(",", "/")
    assert f"| {name}-raiders | `{run}` (champion) | default (2.0) | {shown} |" in report
    return result.stderr


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_coevolved_champion_is_judged_team_by_team_against_the_hand_coded_one(
    tmp_path, monkeypatch
):
    run = make_coevolution_run(tmp_path / "coevo", roles="2, 2")
    monkeypatch.chdir(tmp_path)
    said = judged_by_team(tmp_path, run, 2, "guard:4:3.0", "2,2", checked=("guards",))
    assert f"coevo-raiders flies the champion of the run {run}" in said


@pytest.mark.slow  # a real gp coevolve (about 10 s), then gp compare
def test_a_real_coevolution_run_is_judged_against_the_hand_coded_teams(tmp_path, monkeypatch):
    run = tmp_path / "coevo-real"
    tiny = ["--preset", "coevo-quick", "--set", "population=4", "--set", "evaluations=8",
            "--set", "opponent_k=1", "--set", "hall_of_fame=1", "--set", "champion_trials=1",
            "--set", "time=5", "--seed", "1"]  # fmt: skip
    result = CliRunner().invoke(main, ["coevolve", *tiny, "--out", str(run), "--quiet"])
    assert result.exit_code == 0, result.output
    monkeypatch.chdir(tmp_path)
    checked = ("raiders", "guards", "handcoded-guard")
    judged_by_team(tmp_path, run, 3, "guard:20:5.0", "10,10", checked)
