"""examples/studies/run_study.py end to end on tiny runs (--smoke): the real gp multirun,
simulate and gp compare, and the generated part of a study's page; and the command lines
it makes."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "examples" / "studies" / "run_study.py"
sys.path.insert(0, str(SCRIPT.parent))
import run_study  # noqa: E402
from studies import FULL, SMOKE, STUDIES  # noqa: E402


def _study(name: str, root: Path, docs: Path) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, str(SCRIPT), name, "--smoke", "--root", str(root),
               "--docs", str(docs)]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_a_study_writes_its_page_and_keeps_the_text_around_the_generated_part(tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    page = docs / "nsga2.md"
    page.write_text(
        "# nsga2\n\nhand-written before\n\n<!-- begin generated: run_study.py -->\nold\n"
        "<!-- end generated -->\n\nhand-written after\n"
    )
    done = _study("nsga2", tmp_path / "runs", docs)
    assert done.returncode == 0, done.stderr[-2000:]
    text = page.read_text()
    assert "hand-written before" in text and "hand-written after" in text and "\nold\n" not in text
    for heading in ("## What was run", "## Each run's best on 3 fresh trials",
                    "## The arms compared, paired by seed", "## The arms' fronts",
                    "## gp compare"):  # fmt: skip
        assert heading in text
    table = text.partition("## The arms compared")[0]
    runs = [line for line in table.splitlines() if re.match(r"\| (default|nsga2) \| \d \|", line)]
    assert len(runs) == 4  # the runs table: two runs an arm (smoke)
    assert "on 3 trials from seed 0" in text  # the smoke's gp compare, as flown
    assert {p.name for p in (docs / "nsga2").iterdir()} >= {"runs.png", "compare-report.md"}
    again = _study("nsga2", tmp_path / "runs", docs)  # the arms are reused, not remade
    assert again.returncode == 0 and "(reused)" in again.stderr
    assert page.read_text() == text  # nothing of the machine's timing in the page


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_failing_arm_is_a_message_not_a_traceback(tmp_path):
    root = tmp_path / "runs"
    (root / "default").mkdir(parents=True)
    (root / "default" / "in-the-way").write_text("not a multirun\n")
    done = _study("islands", root, tmp_path / "docs")
    assert done.returncode != 0
    assert "Traceback" not in done.stderr and "gp failed" in done.stderr


def duplicated_sets(command: list[str]) -> list[str]:
    """The parameters a command line gives --set for more than once."""
    names = [command[i + 1].partition("=")[0].strip() for i, word in enumerate(command)
             if word == "--set"]  # fmt: skip
    return sorted({name for name in names if names.count(name) > 1})


def made_up_run(folder: Path, study, roles: list[int]) -> run_study.RunResult:
    """A run as a study reads it: its params.toml (with ``roles``, if any) and summary."""
    folder.mkdir(parents=True)
    shown = ", ".join(map(str, roles))
    (folder / "params.toml").write_text(f'simulate_settings = ""\nroles = [{shown}]\n')
    summary = {"map": "baseline", "time": 160.0, "validation_trials": 100,
               "validation_seed": 1, "vehicles": 20}  # fmt: skip
    judged = {flight.name: 1.0 for flight in study.flights}
    return run_study.RunResult("arm", 0, folder, summary, judged)


@pytest.mark.parametrize("name", sorted(STUDIES))
def test_no_generated_command_line_gives_a_set_twice(name, tmp_path):
    # the heterogeneous study flew runs of roles with --set roles=15/5 --set roles=15/5
    study = STUDIES[name]
    commands = [arm.command(2, 2, tmp_path / arm.name, scale)
                for arm in study.arms for scale in (FULL, SMOKE)]  # fmt: skip
    arms = []
    for arm in study.arms:
        for roles in ([], [15, 5]):
            run = made_up_run(tmp_path / f"{arm.name}-{len(roles)}", study, roles)
            for flight in study.flights:
                out = tmp_path / "refly.json"
                commands.append(["simulate", *run_study.refly_args(run.path, run.summary,
                                                                   flight, out)])  # fmt: skip
                commands.append(["simulate", *run_study.picture_args(run, flight, out)])
        arms.append(run_study.ArmResult(arm, tmp_path, 0.0, False, [], [run]))
    for scale in (FULL, SMOKE):
        commands.append(run_study.compare_command(study, arms, 2, tmp_path / "compare", scale))
    for command in commands:
        assert duplicated_sets(command) == [], " ".join(command)


def test_the_hand_coded_fly_at_the_thesis_s_speed_and_at_the_evolved_s(tmp_path):
    study = STUDIES["bloat"]
    run = made_up_run(tmp_path / "run", study, [])
    arms = [run_study.ArmResult(study.arms[0], tmp_path, 0.0, False, [], [run])]
    command = run_study.compare_command(study, arms, 2, tmp_path / "compare", FULL)
    speeds = [command[i + 1] for i, word in enumerate(command) if word == "--max-speed"]
    assert speeds == ["handcoded=1.0", "handcoded-unit=1.0", "handcoded-2.0=2.0",
                      "handcoded-unit-2.0=2.0"]  # fmt: skip
    assert command.count("handcoded") == 3  # the controller at each speed, and one label


def test_a_flight_s_setting_wins_over_the_run_s_own(tmp_path):
    study = STUDIES["heterogeneous"]
    run = made_up_run(tmp_path / "run", study, [12, 8])
    flight = run_study.Flight("f", "roles=15/5, role_max_speed=2.0/1.0")
    assert run_study.flight_settings(run.path, flight) == [
        "--set", "roles=15/5", "--set", "role_max_speed=2.0/1.0"]  # fmt: skip
    assert run_study.flight_settings(run.path, run_study.Flight("g")) == ["--set", "roles=12/8"]


def test_the_arms_are_compared_paired_by_seed():
    from types import SimpleNamespace as Of

    import study_report

    def arm(name, figures):  # the runs of an arm: seed -> validated fitness
        runs = [Of(summary={"seed": s}, judged={"baseline": f}) for s, f in figures.items()]
        return Of(arm=Of(name=name), runs=runs)

    default = {4357 + r: 100.0 + r for r in range(8)}
    better = {s: f - 10 for s, f in default.items()}  # every seed better by 10
    shuffled = dict(reversed(list(better.items())))  # the pairing is by seed, not by order
    study = Of(flights=[Of(name="baseline")])
    text = study_report._arms_table(study, [arm("default", default), arm("option", shuffled)])
    row = next(line for line in text.splitlines() if line.startswith("| baseline | option |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[2:] == ["8", "93.50", "93.50", "2.45", "8", "-10.00", "0.00", "0.0078", "8"]
