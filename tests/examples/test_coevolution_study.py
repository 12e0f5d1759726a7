"""examples/studies/coevolution.py's readings on hand-made runs: CIAO progress, the tests
against the hand-coded teams, and the modules of two teams it flies."""

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "studies"))
import coevolution  # noqa: E402

HANDCODED = {"raiders": 30_000.0, "guards": 20_000.0, "strikes": 2.0, "interceptions": 8.0}


def made_run(root: Path, seed: int, raiders: float, guards: float, ciao: str) -> Path:
    run = root / f"run-{seed}"
    run.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"seconds": {"elapsed": 50.0}}))
    (run / "ciao.csv").write_text(ciao)
    team = {"strikes": 5.0, "interceptions": 5.0}
    figures = {
        "evolved-vs-evolved": {"raiders": 1.0, "guards": 2.0, **team},
        "evolved-raiders-vs-handcoded": {"raiders": raiders, "guards": 9.0, **team},
        "evolved-guards-vs-handcoded": {"raiders": 9.0, "guards": guards, **team},
    }
    (run / "judged.json").write_text(json.dumps(figures))  # as if flown
    return run


@pytest.mark.parametrize(
    ("ciao", "raiders", "guards"),
    [
        ("generation,raiders,guards\n0,10,10\n1,5,20\n", True, False),
        ("generation,raiders,guards\n0,10,10\n1,10,10\n", False, False),  # no better
        ("generation,raiders,guards\n0,,10\n1,3,4\n", False, True),  # one figure: none
    ],
)
def test_a_side_progresses_when_its_last_champion_beats_its_ancestors_more(
    tmp_path, ciao, raiders, guards
):
    run = made_run(tmp_path, 1, 0.0, 0.0, ciao)
    assert coevolution.ciao_progress(run) == {"raiders": raiders, "guards": guards}


def test_the_page_tests_each_evolved_team_against_the_hand_coded_one(tmp_path):
    ciao = "generation,raiders,guards\n0,10,10\n1,5,20\n"
    runs = [made_run(tmp_path, 4357 + r, 10_000.0 + r, 25_000.0 + r, ciao) for r in range(10)]
    text = coevolution.page(tmp_path, runs, HANDCODED, [50.0] * 10)
    rows = {line.split("|")[1].strip(): line for line in text.splitlines() if "of 10 |" in line}
    # every run's raiders below the hand-coded 30,000; every run's guards above 20,000
    assert "| 10 of 10 | 0.00195 | 0.00391 |" in rows["raiders"]
    assert "| 0 of 10 | 0.00195 | 0.00391 |" in rows["guards"]
    assert "raiders 10 of 10 (sign test p 0.00195), guards 0 of 10" in text


def test_the_modules_flown_are_made_beside_the_runs_and_not_in_them(tmp_path, monkeypatch):
    run = tmp_path / "run-1"
    run.mkdir()
    (run / "champion.sexpr").write_text("Tree 0:\ngetTargetPosition\nTree 1:\nunitVector\n")
    before = sorted(p.name for p in run.iterdir())
    flown = {}

    def fly(controller):
        module = Path(controller)
        flown[module.name] = module.read_text()
        return {"raiders": 1.0, "guards": 2.0, "strikes": 0.0, "interceptions": 0.0}

    monkeypatch.setattr(coevolution, "fly", fly)
    figures = coevolution.judged(run)
    assert sorted(figures) == sorted(["evolved-vs-evolved", *(
        f"evolved-{side}-vs-handcoded" for side in coevolution.SIDES)])  # fmt: skip
    assert sorted(p.name for p in run.iterdir()) == sorted([*before, "judged.json"])
    made = tmp_path / "judged" / "run-1"
    assert sorted(p.name for p in made.iterdir()) == sorted(flown)
    # each team beside the hand-coded other team, composed as gp compare composes it
    raiders = flown["evolved-raiders-vs-handcoded.py"]
    assert "(('champion.py', 0), ('simulator.controllers.handcoded_guard', 1))" in raiders
    guards = flown["evolved-guards-vs-handcoded.py"]
    assert "(('simulator.controllers.handcoded_guard', 0), ('champion.py', 1))" in guards
