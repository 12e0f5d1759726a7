"""Ramped half-and-half: depths spread over 2..6, full and grow, no duplicates."""

import random
from collections import Counter

import pytest

from gp.engine.init import full, grow, half_and_half, initial_population
from gp.engine.tree import depth, is_terminal, paths, size
from gp.errors import GPError
from primitives import PrimitiveSet, primitive_set

T0 = primitive_set("T0")


def leaf_depths(tree):
    return {len(path) + 1 for path, node in paths(tree) if is_terminal(node)}


@pytest.mark.parametrize("tree_depth", [2, 3, 6])
def test_full_puts_every_leaf_at_the_depth(tree_depth):
    rng = random.Random(1)
    for _ in range(50):
        assert leaf_depths(full(T0, tree_depth, rng)) == {tree_depth}


def test_grow_stays_within_the_depth_and_varies_its_shape():
    rng = random.Random(2)
    trees = [grow(T0, 6, rng) for _ in range(300)]
    assert all(2 <= depth(t) <= 6 for t in trees)  # the root is a function (Koza)
    assert any(len(leaf_depths(t)) > 1 for t in trees)
    assert len({depth(t) for t in trees}) >= 4


def test_initial_depths_spread_over_2_to_6_with_both_methods():
    rng = random.Random(3)
    trees = [half_and_half(T0, 2, 6, rng) for _ in range(2000)]
    counts = Counter(depth(t) for t in trees)
    assert set(counts) == {2, 3, 4, 5, 6}
    full_shaped_deep = sum(len(leaf_depths(t)) == 1 for t in trees if depth(t) >= 4)
    ragged = sum(len(leaf_depths(t)) > 1 for t in trees)
    # full: half the trees, a fifth per depth, so 2000 * 0.5 * 0.6 = 600 full trees of depth
    # >= 4 (sd 20); grow almost never makes a perfect tree that deep, but many ragged ones
    assert 520 < full_shaped_deep < 700
    assert ragged > 200


@pytest.mark.parametrize("name", ["T0", "T1", "test1"])
def test_trees_use_only_the_sets_primitives(name):
    pset = primitive_set(name)
    rng = random.Random(4)
    allowed = set(pset.functions) | set(pset.terminals)
    for (tree,) in initial_population(pset, 100, 2, 6, rng):
        for _, node in paths(tree):
            assert (node if is_terminal(node) else node[0]) in allowed


def test_the_initial_population_has_no_duplicates():
    trees = initial_population(T0, 350, 2, 6, random.Random(4357))
    assert len(trees) == 350
    assert len(set(trees)) == 350


def test_redraws_are_bounded_when_duplicates_cannot_be_avoided():
    tiny = PrimitiveSet("tiny", ("vAdd",), ("unitVector",))
    trees = initial_population(tiny, 5, 2, 2, random.Random(5), redraws=100)
    assert trees == [(("vAdd", "unitVector", "unitVector"),)] * 5


def test_the_same_seed_gives_the_same_population():
    one = initial_population(T0, 50, 2, 6, random.Random(9))
    two = initial_population(T0, 50, 2, 6, random.Random(9))
    assert one == two
    assert one != initial_population(T0, 50, 2, 6, random.Random(10))


@pytest.mark.parametrize("max_size", [3, 10, 40])
def test_a_size_limit_holds_for_the_initial_population_too(max_size):
    trees = initial_population(T0, 200, 2, 6, random.Random(3), max_size=max_size)
    assert max(size(t) for (t,) in trees) <= max_size
    unlimited = initial_population(T0, 200, 2, 6, random.Random(3))
    assert max(size(t) for (t,) in unlimited) > max_size  # the limit did something


def test_a_size_limit_no_initial_tree_can_meet_is_refused():
    with pytest.raises(GPError, match=r"max_size = 2: no initial tree of at most 2 nodes"):
        initial_population(T0, 5, 2, 6, random.Random(3), max_size=2)


@pytest.mark.parametrize("count", [2, 3])
def test_an_individual_of_several_trees_draws_each_as_one_tree(count):
    individuals = initial_population(T0, 100, 2, 6, random.Random(4), trees=count)
    assert all(len(i) == count for i in individuals) and len(set(individuals)) == 100
    assert all(2 <= depth(t) <= 6 for i in individuals for t in i)
    assert len({t for i in individuals for t in i}) > 150  # trees of one individual differ
    limited = initial_population(T0, 100, 2, 6, random.Random(4), max_size=12, trees=count)
    assert max(sum(size(t) for t in i) for i in limited) <= 12
    with pytest.raises(GPError, match=f"no initial individual of {count} trees of at most 5"):
        initial_population(T0, 5, 2, 6, random.Random(3), max_size=5, trees=count)
