import json

import pytest

from gp.errors import GPError
from gp.experiments.arms import compare_arms, read_arm

JUDGED = {"map": "baseline", "vehicles": 20, "time": 160.0, "validation_trials": 100}


def multirun(folder, figures, key="champion_fitness", **judged):
    """A gp multirun directory as gp arms reads it: seed -> the run's figure (None: the run
    is not finished)."""
    folder.mkdir(parents=True)
    (folder / "multirun.json").write_text("{}")
    for r, (seed, figure) in enumerate(figures.items()):
        run = folder / f"run-{r:03d}"
        run.mkdir()
        if figure is not None:
            summary = {"seed": seed, key: figure, **JUDGED, **judged}
            (run / "summary.json").write_text(json.dumps(summary))
    return folder


SEEDS = range(4357, 4367)


def test_arms_that_share_seeds_are_paired_by_seed(tmp_path):
    reference = read_arm(multirun(tmp_path / "a", {s: 100.0 + s for s in SEEDS}), "a")
    better = read_arm(multirun(tmp_path / "b", {s: 90.0 + s for s in SEEDS}), "b")
    first, row = compare_arms([reference, better])
    assert first["test"] == "reference" and first["runs"] == 10
    # every seed 10 better: the exact test's 2 / 2^10, one arm so no Holm factor
    assert (row["test"], row["pairs"], row["better_in"]) == ("Wilcoxon signed-rank", 10, 10)
    assert row["median_difference"] == -10.0 and row["a12"] == 0.0
    assert row["p"] == pytest.approx(2 / 2**10) and row["p_holm"] == row["p"]
    assert row["detectable"] == 9


def test_an_unfinished_run_is_left_out_and_the_pairs_are_the_shared_seeds(tmp_path):
    reference = read_arm(multirun(tmp_path / "a", {s: 100.0 for s in SEEDS}), "a")
    figures = {s: 99.0 for s in SEEDS} | {4366: None, 4400: 1.0}  # 4400: no pair for it
    arm = read_arm(multirun(tmp_path / "b", figures), "b")
    row = compare_arms([reference, arm])[1]
    assert (row["runs"], row["pairs"], row["better_in"]) == (10, 9, 9)


def test_arms_of_other_seeds_are_compared_unpaired(tmp_path):
    reference = read_arm(multirun(tmp_path / "a", {s: float(s) for s in SEEDS}), "a")
    other = read_arm(multirun(tmp_path / "b", {s + 100: float(s) - 5 for s in SEEDS}), "b")
    row = compare_arms([reference, other])[1]
    assert row["test"].startswith("Mann–Whitney") and row["pairs"] == 0
    # b = a − 5 on other seeds: 10 of the 100 pairs have b > a and 5 tie, so A12 = 12.5 %
    assert row["a12"] == pytest.approx(0.125)
    assert row["p"] is not None and row["detectable"] is None


def test_holm_runs_over_every_arm_compared(tmp_path):
    six = range(4357, 4363)
    arms = [read_arm(multirun(tmp_path / "a", {s: 100.0 + s for s in six}), "a")]
    for name in ("b", "c"):
        arms.append(read_arm(multirun(tmp_path / name, {s: 90.0 + s for s in six}), name))
    alone, *both = (compare_arms(arms[:2])[1], *compare_arms(arms)[1:])
    assert alone["p"] == alone["p_holm"] == pytest.approx(2 / 2**6)
    assert [r["p_holm"] for r in both] == pytest.approx([2 * alone["p"]] * 2)
    # 6 seeds all one way: 2 / 64 < 0.05 for one test, not below 0.025 for two
    assert (alone["detectable"], both[0]["detectable"]) == (6, None)


def test_a_run_without_a_champion_is_judged_by_its_best_and_says_so(tmp_path):
    arm = read_arm(multirun(tmp_path / "a", {4357: 5.0}, key="validated_fitness"), "a")
    assert arm.by == "best of run" and arm.figures == {4357: 5.0}


def edited(folder, changes):
    """Two runs, the second's summary.json given ``changes``."""
    multirun(folder, {4357: 1.0, 4358: 2.0})
    path = folder / "run-001" / "summary.json"
    path.write_text(json.dumps(json.loads(path.read_text()) | changes))
    return folder


def two_kinds(folder):
    multirun(folder, {4357: 1.0, 4358: None})
    (folder / "run-001" / "summary.json").write_text(
        json.dumps({"seed": 4358, "champion_fitness": 1.0, **JUDGED, "map": "map3"})
    )
    return folder


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p.mkdir() or p, "expected a gp multirun directory"),
        (lambda p: multirun(p, {4357: None}), "expected finished runs"),
        (lambda p: multirun(p, {4357: 1.0}, key="best_fitness"),
         "expected a figure on fresh trials .*validation_trials = 0"),
        (lambda p: two_kinds(p), "judged on different trials"),
        (lambda p: edited(p, {"seed": 4357}), "seed 4357 again .* expected one run a seed"),
        (lambda p: edited(p, {"seed": 4358.7}), "seed 4358.7: expected a whole number"),
        (lambda p: edited(p, {"seed": True}), "seed True: expected a whole number"),
        (lambda p: edited(p, {"champion_fitness": float("nan")}),
         "champion_fitness nan: expected a finite number"),  # not silently its best of run
        (lambda p: edited(p, {"champion_fitness": True}), "champion_fitness True: expected a"),
    ],
)  # fmt: skip
def test_what_cannot_be_an_arm_is_refused(tmp_path, make, message):
    with pytest.raises(GPError, match=message):
        read_arm(make(tmp_path / "arm"), "arm")


def test_arms_judged_on_other_trials_or_alone_are_refused(tmp_path):
    a = read_arm(multirun(tmp_path / "a", {4357: 1.0}), "a")
    b = read_arm(multirun(tmp_path / "b", {4357: 1.0}, map="map3"), "b")
    with pytest.raises(GPError, match="b is judged on map map3.*a on map baseline.*same trials"):
        compare_arms([a, b])
    with pytest.raises(GPError, match="at least two multirun directories to compare, got 1"):
        compare_arms([a])
    with pytest.raises(GPError, match="a label for each arm of its own, got a, a"):
        compare_arms([a, a])


def test_only_gp_multirun_s_run_folders_are_read(tmp_path):
    folder = multirun(tmp_path / "a", {4357: 1.0})
    (folder / "run-notes").mkdir()
    (folder / "run-notes" / "summary.json").write_text('{"seed": 1, "champion_fitness": 0}')
    assert read_arm(folder, "a").figures == {4357: 1.0}
