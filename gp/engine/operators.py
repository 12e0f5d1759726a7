"""Selection, breeding and replacement (docs/model.md §9; ECJ's Koza defaults).

Every function takes the run's ``random.Random`` explicitly; the order in which they draw
from it is part of what makes a run a function of its seed.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence

from gp.engine.init import grow
from gp.engine.tree import Path, Tree, depth, is_terminal, paths, replace, size, subtree
from gp.params import Breeding
from primitives import PrimitiveSet


def tournament(
    fitnesses: Sequence[float],
    size: int,
    rng: random.Random,
    sizes: Sequence[int] | None = None,
) -> int:
    """Index of the fittest (lowest) of ``size`` members drawn with replacement; ties: the
    smaller tree when ``sizes`` are given (lexicographic parsimony), else the first."""
    best = rng.randrange(len(fitnesses))
    for _ in range(size - 1):
        contender = rng.randrange(len(fitnesses))
        if fitnesses[contender] < fitnesses[best] or (
            sizes is not None
            and fitnesses[contender] == fitnesses[best]
            and sizes[contender] < sizes[best]
        ):
            best = contender
    return best


def _too_big(child: Tree, rules: Breeding) -> bool:
    return depth(child) > rules.max_depth or (rules.max_size > 0 and size(child) > rules.max_size)


def pick_point(tree: Tree, internal_prob: float, rng: random.Random) -> Path:
    """A node of ``tree``: an internal one (the root included) with probability
    ``internal_prob``, else a leaf; uniform within the kind. A lone terminal is its own leaf."""
    internal: list[Path] = []
    leaves: list[Path] = []
    for path, node in paths(tree):
        (leaves if is_terminal(node) else internal).append(path)
    if internal and rng.random() < internal_prob:
        return rng.choice(internal)
    return rng.choice(leaves)


def crossover(mother: Tree, father: Tree, rules: Breeding, rng: random.Random) -> Tree:
    """Koza subtree crossover: ``mother`` with one subtree replaced by one of ``father``'s.

    A child deeper than ``rules.max_depth`` (or larger than ``rules.max_size``) is replaced
    by a copy of ``mother``."""
    at_mother = pick_point(mother, rules.internal_point_prob, rng)
    at_father = pick_point(father, rules.internal_point_prob, rng)
    child = replace(mother, at_mother, subtree(father, at_father))
    return mother if _too_big(child, rules) else child


def mutation(parent: Tree, pset: PrimitiveSet, rules: Breeding, rng: random.Random) -> Tree:
    """Subtree mutation: a node replaced by a new grow tree (ECJ: depth 5); depth rule as above."""
    at = pick_point(parent, rules.internal_point_prob, rng)
    new = grow(pset, rules.mutation_depth, rng, root_function=False)
    child = replace(parent, at, new)
    return parent if _too_big(child, rules) else child


def breed(
    trees: Sequence[Tree],
    fitnesses: Sequence[float],
    pset: PrimitiveSet,
    rules: Breeding,
    rng: random.Random,
    choose: Callable[[], int] | None = None,
) -> tuple[Tree, str]:
    """One child and the name of the operator that made it, parents by tournament on the
    fitness, or each the index ``choose()`` draws (NSGA-II's tournament: gp.engine.selection)."""
    total = rules.crossover_prob + rules.reproduction_prob + rules.mutation_prob
    draw = rng.random() * total
    sizes = [size(t) for t in trees] if rules.parsimony and choose is None else None

    def parent() -> Tree:
        if choose is not None:
            return trees[choose()]
        return trees[tournament(fitnesses, rules.tournament_size, rng, sizes)]

    if draw < rules.crossover_prob:
        return crossover(parent(), parent(), rules, rng), "crossover"
    if draw < rules.crossover_prob + rules.reproduction_prob:
        return parent(), "reproduction"
    return mutation(parent(), pset, rules, rng), "mutation"


def replacement(population_size: int, rng: random.Random) -> int:
    """The member a child replaces: uniform at random (ECJ's steady-state default)."""
    return rng.randrange(population_size)
