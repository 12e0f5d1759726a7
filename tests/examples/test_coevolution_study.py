"""examples/studies/coevolution.py's readings on hand-made runs: CIAO progress, the tests
against the hand-coded teams, and the mixed module's two teams."""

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


def test_a_mixed_module_flies_the_evolved_team_beside_the_hand_coded_one(tmp_path):
    from types import SimpleNamespace

    import numpy as np

    evolved = tmp_path / "champion.py"
    evolved.write_text(
        "ROLES = 2\nTERMINALS = ('getTargetPosition',)\n"
        "def control(s, role):\n    return s.getTargetPosition * (role + 10)\n"
    )
    module = tmp_path / "mixed.py"
    module.write_text(coevolution.MIXED.format(what="x", evolved=str(evolved), role=0))
    namespace: dict = {}
    exec(compile(module.read_text(), str(module), "exec"), namespace)  # noqa: S102
    senses = SimpleNamespace(
        getTargetPosition=np.ones((2, 3)), myCurVelocity=np.zeros((2, 3)),
        getClosestEnemy=np.zeros((2, 3)), avoidVector=np.zeros((2, 3)),
    )  # fmt: skip
    assert (namespace["control"](senses, 0) == 10).all()  # the evolved raiders' tree
    hand = namespace["hand"].control(senses, 1)
    assert (namespace["control"](senses, 1) == hand).all()  # the hand-coded guards
    assert set(namespace["TERMINALS"]) >= {"getTargetPosition", "getClosestEnemy"}
