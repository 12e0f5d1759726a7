"""Operators: tournament and replacement statistics, crossover points, the depth limit."""

import random
from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from gp.engine.init import full, half_and_half
from gp.engine.operators import (
    Breeding,
    breed,
    crossover,
    mutation,
    pick_point,
    replacement,
    tournament,
)
from gp.engine.tree import depth, is_terminal, parse, paths, replace, size, subtree
from primitives import primitive_set

T0 = primitive_set("T0")
RULES = Breeding()


def test_tournament_matches_the_order_statistics_probability():
    # N distinct fitnesses, k drawn with replacement: the r-th best (r = 1..N) wins with
    # probability ((N - r + 1)^k - (N - r)^k) / N^k.
    n, k, draws = 10, 7, 40_000
    fitnesses = [float(x) for x in random.Random(0).sample(range(100), n)]
    rank = {i: sorted(fitnesses).index(f) + 1 for i, f in enumerate(fitnesses)}
    rng = random.Random(1)
    counts = Counter(rank[tournament(fitnesses, k, rng)] for _ in range(draws))
    expected = [((n - r + 1) ** k - (n - r) ** k) / n**k * draws for r in range(1, n + 1)]
    observed = [counts.get(r, 0) for r in range(1, n + 1)]
    kept = [(o, e) for o, e in zip(observed, expected, strict=True) if e >= 5]
    chi = stats.chisquare(
        [o for o, _ in kept],
        [e * sum(o for o, _ in kept) / sum(e for _, e in kept) for _, e in kept],
    )
    assert chi.pvalue > 1e-3
    assert counts[1] / draws == pytest.approx(1 - 0.9**7, abs=0.01)


def test_tournament_prefers_lower_fitness_and_size_one_is_uniform():
    rng = random.Random(2)
    assert tournament([5.0, 1.0, 3.0], 200, rng) == 1
    counts = Counter(tournament([3.0, 1.0, 2.0, 0.0], 1, rng) for _ in range(20_000))
    assert stats.chisquare([counts[i] for i in range(4)]).pvalue > 1e-3


def test_replacement_is_uniform():
    rng = random.Random(3)
    counts = Counter(replacement(20, rng) for _ in range(40_000))
    assert set(counts) == set(range(20))
    assert stats.chisquare([counts[i] for i in range(20)]).pvalue > 1e-3


def test_crossover_points_are_internal_nine_times_in_ten_and_uniform_within_kind():
    tree = parse(
        "(vAdd (vSub unitVector doubleVector) (vMult myCurVelocity (vDiv unitVector unitVector)))"
    )
    internal = [p for p, node in paths(tree) if not is_terminal(node)]
    leaves = [p for p, node in paths(tree) if is_terminal(node)]
    rng = random.Random(4)
    draws = 30_000
    counts = Counter(pick_point(tree, 0.9, rng) for _ in range(draws))
    share_internal = sum(counts[p] for p in internal) / draws
    assert share_internal == pytest.approx(0.9, abs=4 * (0.09 / draws) ** 0.5)
    assert () in counts  # the root may be chosen
    for kind in (internal, leaves):
        assert stats.chisquare([counts[p] for p in kind]).pvalue > 1e-3


def test_a_lone_terminal_is_its_own_crossover_point():
    assert pick_point("unitVector", 0.9, random.Random(5)) == ()


def test_crossover_puts_one_subtree_of_the_father_at_one_point_of_the_mother():
    mother = parse("(vAdd (vSub unitVector doubleVector) myCurVelocity)")
    father = parse("(vMult (normalize getTargetPosition) getAvgVelocity)")
    possible = {
        replace(mother, at_m, subtree(father, at_f))
        for at_m, _ in paths(mother)
        for at_f, _ in paths(father)
    }
    rng = random.Random(6)
    children = {crossover((mother,), (father,), RULES, rng)[0] for _ in range(3000)}
    assert children <= possible
    assert children == possible  # every pair of points occurs


def test_a_too_deep_crossover_child_is_a_copy_of_the_mother():
    rng = random.Random(7)
    mother, father = full(T0, 4, rng), full(T0, 4, rng)
    deep = Breeding(max_depth=4, internal_point_prob=1.0)
    results = [crossover((mother,), (father,), deep, rng)[0] for _ in range(300)]
    for child in results:
        assert depth(child) <= 4
    # replacing a depth-3 node of the mother by the father's root (depth 4) is too deep
    too_deep = replace(mother, (0, 0), father)
    assert depth(too_deep) > 4
    assert mother in results


trees = st.integers(0, 2**32).map(lambda seed: half_and_half(T0, 2, 6, random.Random(seed)))


@settings(max_examples=200, deadline=None)
@given(trees, trees, st.integers(0, 2**32), st.integers(2, 8))
def test_the_depth_limit_is_never_exceeded(mother, father, seed, limit):
    rules = Breeding(max_depth=max(limit, depth(mother)))
    rng = random.Random(seed)
    child = crossover((mother,), (father,), rules, rng)[0]
    assert depth(child) <= rules.max_depth
    mutant = mutation((mother,), T0, rules, rng)[0]
    assert depth(mutant) <= rules.max_depth


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 2**32))
def test_many_generations_of_breeding_stay_within_17(seed):
    rng = random.Random(seed)
    population = [(half_and_half(T0, 2, 6, rng),) for _ in range(20)]
    fitnesses = [rng.random() for _ in population]
    for _ in range(200):
        child, _, _ = breed(population, fitnesses, T0, RULES, rng)
        index = replacement(len(population), rng)
        population[index], fitnesses[index] = child, rng.random()
        assert depth(child[0]) <= 17


@pytest.mark.parametrize(
    ("rules", "expected"),
    [
        (Breeding(), {"crossover": 0.9, "reproduction": 0.1}),
        (
            Breeding(crossover_prob=0.1, reproduction_prob=0.9),
            {"crossover": 0.1, "reproduction": 0.9},
        ),
        (Breeding(crossover_prob=0.0, reproduction_prob=0.0, mutation_prob=1.0), {"mutation": 1.0}),
    ],
)
def test_operators_are_chosen_with_their_probabilities(rules, expected):
    rng = random.Random(8)
    population = [(half_and_half(T0, 2, 6, rng),) for _ in range(30)]
    fitnesses = list(range(30))
    counts = Counter(breed(population, fitnesses, T0, rules, rng)[1] for _ in range(5000))
    assert set(counts) == set(expected)
    for name, share in expected.items():
        assert counts[name] / 5000 == pytest.approx(share, abs=0.02)


def test_reproduction_copies_a_tournament_winner():
    rng = random.Random(9)
    population = [(half_and_half(T0, 2, 6, rng),) for _ in range(30)]
    rules = Breeding(crossover_prob=0.0, reproduction_prob=1.0, tournament_size=30)
    fitnesses = [float(i) for i in range(30)]
    winners = Counter(breed(population, fitnesses, T0, rules, rng)[0] for _ in range(200))
    assert winners.most_common(1)[0][0] == population[0]


def test_parsimony_breaks_ties_toward_the_smaller_tree():
    fitnesses, sizes = [5.0, 5.0, 7.0], [9, 3, 1]
    wins = Counter(tournament(fitnesses, 3, random.Random(s), sizes) for s in range(300))
    plain = Counter(tournament(fitnesses, 3, random.Random(s)) for s in range(300))
    assert wins[1] > wins[0] and wins[0] < plain[0]  # of equal fitness, the smaller wins more
    assert wins[2] == plain[2]  # fitness first: the tiny, worse tree wins only when alone


def test_a_child_over_max_size_is_a_copy_of_its_parent():
    mother = ("vAdd", "unitVector", "doubleVector")
    father = (
        "vSub",
        ("vAdd", "unitVector", "myCurVelocity"),
        ("vMult", "unitVector", "unitVector"),
    )
    small = Breeding(max_size=3, internal_point_prob=1.0)
    children = [crossover((mother,), (father,), small, random.Random(s))[0] for s in range(50)]
    assert all(size(c) <= 3 for c in children) and mother in children
    free = [crossover((mother,), (father,), Breeding(internal_point_prob=1.0), random.Random(s))[0]
            for s in range(50)]  # fmt: skip
    assert max(size(c) for c in free) > 3


# --- issue 22: individuals of several trees (ECJ's multi-tree convention)

three_trees = st.tuples(trees, trees, trees)


@settings(max_examples=150, deadline=None)
@given(three_trees, three_trees, st.integers(0, 2**32))
def test_crossover_of_several_trees_swaps_within_one_tree_of_the_same_index(mother, father, seed):
    child = crossover(mother, father, RULES, random.Random(seed))
    changed = [k for k in range(3) if child[k] != mother[k]]
    assert len(child) == 3 and len(changed) <= 1
    for k in changed:
        possible = {
            replace(mother[k], at_m, subtree(father[k], at_f))
            for at_m, _ in paths(mother[k])
            for at_f, _ in paths(father[k])
        }
        assert child[k] in possible


def test_crossover_and_mutation_reach_every_tree():
    rng = random.Random(3)
    mother = tuple(full(T0, 3, rng) for _ in range(3))
    father = tuple(full(T0, 3, rng) for _ in range(3))
    crossed, mutated = set(), set()
    for _ in range(300):
        crossed |= {
            k for k, t in enumerate(crossover(mother, father, RULES, rng)) if t != mother[k]
        }
        mutant = mutation(mother, T0, RULES, rng)
        mutated |= {k for k, t in enumerate(mutant) if t != mother[k]}
    assert crossed == mutated == {0, 1, 2}


def test_the_depth_limit_holds_for_each_tree_and_the_size_limit_for_their_sum():
    rng = random.Random(11)
    mother = (full(T0, 4, rng), "unitVector")
    father = (full(T0, 4, rng), full(T0, 4, rng))
    deep = Breeding(max_depth=4, internal_point_prob=1.0)
    for _ in range(200):
        assert all(depth(t) <= 4 for t in crossover(mother, father, deep, rng))
    total = size(mother[0]) + size(mother[1])
    tight = Breeding(max_size=total, internal_point_prob=1.0)
    children = [crossover(mother, father, tight, rng) for _ in range(200)]
    assert all(size(a) + size(b) <= total for a, b in children)
    assert mother in children  # growing the lone terminal of tree 1 breaks the sum's limit
