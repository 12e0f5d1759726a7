"""The end of an NSGA-II run: front.csv, front/ and front.png in the run directory."""

import csv
import json

import pytest
from PIL import Image

from gp.engine.objectives import NAMES, WEIGHTS
from gp.engine.population import Member
from gp.plots.front import front_title
from gp.run.front import front_of
from gp.run.runner import execute, new_run
from tests.gp.fakes import MODES, ObjectiveEvaluator, small_params


def dominates(a, b):
    """a is at least as good as b everywhere and better somewhere (WEIGHTS' directions)."""
    wa, wb = ([w * v for w, v in zip(WEIGHTS, x, strict=True)] for x in (a, b))
    return all(x >= y for x, y in zip(wa, wb, strict=True)) and wa != wb


def finished(tmp_path, mode):
    params = small_params().replace(**MODES[mode])
    run_dir, state = new_run(tmp_path / "run", params)
    summary = execute(run_dir, params, state, ObjectiveEvaluator(), show_progress=False)
    return run_dir.path, summary, state


@pytest.mark.parametrize("mode", ["nsga2", "nsga2-islands"])
def test_the_front_is_the_final_populations_non_dominated_members(tmp_path, mode):
    run, summary, state = finished(tmp_path, mode)
    with open(run / "front.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert summary["front_size"] == len(rows) > 1
    front = [tuple(float(r[name]) for name in NAMES) for r in rows]
    assert not any(dominates(a, b) for a in front for b in front)
    final = {m.evaluation: m for m in state.population}
    for evaluation, member in final.items():  # every other member is dominated by one
        if str(evaluation) not in {r["evaluation"] for r in rows}:
            assert any(dominates(f, member.objectives) for f in front)
    fitnesses = [float(r["fitness"]) for r in rows]
    assert fitnesses == sorted(fitnesses)  # best fitness first
    files = sorted(p.name for p in (run / "front").iterdir())
    assert files == sorted(f"ind-{int(r['evaluation']):06d}.sexpr" for r in rows)
    for r in rows:
        assert (run / "front" / f"ind-{int(r['evaluation']):06d}.sexpr").read_text() == (
            r["sexpr"] + "\n"
        )
    assert (run / "front.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads((run / "summary.json").read_text())["selection"] == "nsga2"


@pytest.mark.parametrize("mode", ["nsga2", "nsga2-islands"])
def test_front_png_counts_the_members_and_the_distinct_ones(tmp_path, mode):
    run, summary, state = finished(tmp_path, mode)
    title = Image.open(run / "front.png").text["Title"]
    islands = MODES[mode].get("islands", 1)
    members = len(state.population)
    distinct = len({m.evaluation for m in state.population})
    assert members == islands * (MODES[mode].get("population") or 20)
    where = f" on {islands} islands" if islands > 1 else ""
    assert f"final population of {members} members{where}" in title
    assert (f"{distinct} distinct" in title) == (distinct != members)
    assert f"its non-dominated front: {summary['front_size']};" in title


@pytest.mark.parametrize(
    ("counts", "expected"),
    [
        ((20, 1, 20, 20, 5), "final population of 20 members\n"),
        ((30, 2, 19, 19, 5), "30 members on 2 islands, 19 distinct (a migrant counts once)\n"),
        ((30, 2, 19, 17, 5), "19 distinct (a migrant counts once), 2 failed, not drawn\n"),
        ((20, 1, 20, 18, 5), "of 20 members, 2 failed, not drawn\n"),
    ],
)
def test_the_front_title_says_what_is_counted(counts, expected):
    assert expected in front_title("run", *counts)


def test_a_fitness_run_writes_no_front(tmp_path):
    run, summary, _ = finished(tmp_path, "islands")
    assert "front_size" not in summary
    assert not (run / "front.csv").exists() and not (run / "front").exists()


def member(evaluation, objectives, fitness=1.0):
    return Member(("unitVector",), fitness, evaluation, 0, objectives)


def test_front_of_keeps_the_non_dominated_best_fitness_first():
    members = [
        member(0, (0, 1, 1, 5), 30.0),
        member(1, (1, 2, 2, 4), 10.0),  # dominated by 0
        member(2, (2, 0, 5, 0), 20.0),
        member(3, (0, 1, 1, 5), 20.0),  # the same objectives as 0: both on the front
    ]
    assert [m.evaluation for m in front_of(members)] == [2, 3, 0]
