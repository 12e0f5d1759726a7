"""examples/studies/search.py's verdicts on hand-made runs: pairing by seed, Holm, counts."""

import statistics
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "studies"))
import search  # noqa: E402


def run(seed, best, champion, distinct=5):
    trials = [champion - 1, champion + 1]
    return search.RunFigures(
        seed=seed, best=best, champion=champion, champion_trials=trials,
        best_trials=[best - 1, best + 1], distinct=[distinct],
        summary={"best_size": 3, "champion_size": 7, "flights_saved": 10, "wall_seconds": 60.0,
                 "best_fitness": best / 2},
        best_so_far=[best],
    )  # fmt: skip


SEEDS = range(4357, 4367)


@pytest.fixture
def results():
    test5 = [run(s, best=100_000 + i, champion=90_000 + i) for i, s in enumerate(SEEDS)]
    better = [run(s, best=70_000, champion=50_000 + i) for i, s in enumerate(SEEDS)]
    return {"test5-best": test5, "test5": test5, "search": better}


def test_arms_are_paired_with_the_thesis_best_of_run_by_seed(results):
    rows = {row["arm"]: row for row in search.paired_rows(results)}
    assert set(rows) == {"test5", "search"}
    assert rows["search"]["n pairs"] == 10 and rows["search"]["better in"] == 10
    assert rows["search"]["paired A12"] == 0.0  # every seed's champion below its best of run
    assert rows["search"]["Wilcoxon p"] == pytest.approx(2 / 2**10)
    assert rows["search"]["Holm p"] == pytest.approx(2 * 2 / 2**10)  # two comparisons
    assert rows["test5"]["median difference"] == -10_000


def test_a_seed_missing_from_the_reference_is_left_out_of_the_pairs(results):
    results["search"] = results["search"][:4] + [run(9999, 1.0, 1.0)]
    row = next(r for r in search.paired_rows(results) if r["arm"] == "search")
    assert row["n pairs"] == 4 and row["detectable"] is None  # 4 pairs cannot show anything


def test_arm_rows_count_the_bad_runs_and_the_wins_over_the_hand_coded(results):
    hand = {"1.0": [60_000.0, 60_010.0, 59_990.0], "2.0": [20_000.0, 20_010.0, 19_990.0]}
    results["search"][0] = run(4357, 70_000, 95_000)
    rows = {row["arm"]: row for row in search.arm_rows(results, hand)}
    assert rows["search"]["worse than 94,000"] == 1
    assert rows["search"]["beat handcoded 1.0"] == 9 and rows["search"]["beat handcoded 2.0"] == 0
    assert rows["test5-best"]["judged by"] == "best"
    assert rows["test5-best"]["median"] == statistics.median(100_000 + i for i in range(10))


def test_each_option_is_also_paired_with_the_champion_alone(results):
    rows = {row["arm"]: row for row in search.paired_rows(results, search.OPTIONS_REFERENCE)}
    assert set(rows) == {"search"}  # neither the reference nor the best of run's arm
    assert rows["search"]["median difference"] == -40_000  # 50,000 + i against 90,000 + i
    assert rows["search"]["Holm p"] == pytest.approx(2 / 2**10)  # a family of one


def made_runs(folder, seeds, finished=True):
    for r, seed in enumerate(seeds):
        run_dir = folder / f"run-{r:03d}"
        run_dir.mkdir(parents=True)
        if finished:
            (run_dir / "summary.json").write_text(f'{{"seed": {seed}}}')


def test_an_arm_s_runs_are_read_over_its_parts_by_seed(tmp_path):
    arm = search.Arm("tworst", "t", (), 5)
    made_runs(tmp_path / "tworst", [4357, 4358, 4359])
    made_runs(tmp_path / "tworst-b", [4360, 4361, 4362])
    made_runs(tmp_path / "tworst-c", [4363], finished=False)  # still flying: not yet read
    made_runs(tmp_path / "tworst10x", [4357])  # another arm's
    seeds = [search._seed(r) for r in search.finished_runs(tmp_path, arm)]
    assert seeds == [4357, 4358, 4359, 4360, 4361]  # the planned 5, the first seeds


def test_a_short_arm_is_extended_by_a_part_of_the_next_seeds(tmp_path, monkeypatch):
    made = []
    monkeypatch.setattr(search, "_multirun", lambda how, workers: made.append(how))
    arm = search.Arm("memory", "m", ("--preset", "thesis-test5"), 5)
    made_runs(tmp_path / "memory", [4357, 4358])
    (tmp_path / "memory" / "aggregate.json").write_text("{}")
    search.make(tmp_path, arm, 2)
    assert made == [["--preset", "thesis-test5", "--runs", "3", "--seed", "4359", "--out",
                     str(tmp_path / "memory-b")]]  # fmt: skip


def test_a_stopped_part_is_resumed_before_anything_new_is_made(tmp_path, monkeypatch):
    made = []
    monkeypatch.setattr(search, "_multirun", lambda how, workers: made.append(how))
    arm = search.Arm("search10x", "s", (), 3)
    made_runs(tmp_path / "search10x", [4357])
    (tmp_path / "search10x" / "aggregate.json").write_text("{}")
    made_runs(tmp_path / "search10x-b", [4358, 4359])
    search.make(tmp_path, arm, 2)
    assert made == [["--resume", str(tmp_path / "search10x-b")]]  # its runs finished: no more
