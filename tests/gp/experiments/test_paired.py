"""Arms paired by seed with a reference: which seeds pair, the test, Holm's family."""

import pytest

from gp.experiments.paired import paired_against
from gp.experiments.stats import wilcoxon_signed_rank

REFERENCE = {seed: 100.0 + seed for seed in range(10)}


def test_only_the_seeds_both_have_are_paired():
    arm = {seed: 90.0 + seed for seed in range(3, 14)}  # seeds 10-13: no reference run
    row = paired_against(REFERENCE, {"a": arm})[0]
    assert (row.pairs, row.better_in, row.median_difference) == (7, 7, -10.0)
    assert row.p == wilcoxon_signed_rank([arm[s] for s in range(3, 10)],
                                         [REFERENCE[s] for s in range(3, 10)]).p  # fmt: skip


@pytest.mark.parametrize(
    ("seeds", "tested"),
    [(range(10), True), (range(6), True), (range(5), False), ([], False)],
)
def test_an_arm_too_small_to_show_anything_is_not_tested(seeds, tested):
    row = paired_against(REFERENCE, {"a": {s: REFERENCE[s] - 1 for s in seeds}})[0]
    assert (row.p is not None, row.p_holm is not None, row.detectable is not None) == (
        tested, tested, tested)  # fmt: skip


def test_holm_counts_only_the_arms_tested():
    better = {s: REFERENCE[s] - 1 - s / 64 for s in range(10)}  # no ties: the exact test
    alone = paired_against(REFERENCE, {"a": better})[0]
    beside_a_small_arm = paired_against(REFERENCE, {"a": better, "b": {0: 1.0, 1: 2.0}})
    assert beside_a_small_arm[0].p_holm == alone.p_holm == alone.p  # family of one
    two = paired_against(REFERENCE, {"a": better, "c": dict(better)})
    assert two[0].p_holm == pytest.approx(2 * alone.p)  # two equal p: both times two
    twelve = {s: float(s) for s in range(12)}
    fewer = {s: s - 1.0 - s / 64 for s in range(12)}  # no ties: with them, 1 s of permutations
    one, both = (paired_against(twelve, {"a": fewer, "c": fewer} if m == 2 else {"a": fewer})
                 for m in (1, 2))  # fmt: skip
    assert (one[0].detectable, both[0].detectable) == (10, 11)  # m = 2 asks more seeds


@pytest.mark.parametrize(
    ("arm", "a12"),
    [({s: REFERENCE[s] + 1 for s in range(10)}, 1.0), (dict(REFERENCE), 0.5),
     ({s: REFERENCE[s] - (s % 2) for s in range(10)}, 0.25)],
)  # fmt: skip
def test_paired_a12_is_the_share_of_seeds_the_arm_is_higher(arm, a12):
    assert paired_against(REFERENCE, {"a": arm})[0].a12 == a12
