"""Selection, breeding and replacement (docs/model.md §9; ECJ's Koza defaults).

Every function takes the run's ``random.Random`` explicitly; the order in which they draw
from it is part of what makes a run a function of its seed.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence

from gp.engine.init import grow
from gp.engine.tree import (
    Path,
    Tree,
    Trees,
    depth,
    is_terminal,
    paths,
    replace,
    subtree,
    trees_size,
)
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


def _too_big(child: Trees, rules: Breeding) -> bool:
    deep = any(depth(tree) > rules.max_depth for tree in child)
    return deep or (rules.max_size > 0 and trees_size(child) > rules.max_size)


def _tree_index(individual: Trees, rng: random.Random) -> int:
    """The tree an operator works on: one drawn uniformly where there are several (ECJ's
    multi-tree convention); nothing drawn for one, so that such runs stay as they were."""
    return rng.randrange(len(individual)) if len(individual) > 1 else 0


def _with_tree(individual: Trees, index: int, tree: Tree) -> Trees:
    return (*individual[:index], tree, *individual[index + 1 :])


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


def crossover(mother: Trees, father: Trees, rules: Breeding, rng: random.Random) -> Trees:
    """Koza subtree crossover: ``mother`` with one subtree of one of its trees replaced by
    one of ``father``'s tree of the same index.

    A child with a tree deeper than ``rules.max_depth`` (or larger than ``rules.max_size``
    in all) is replaced by a copy of ``mother``."""
    k = _tree_index(mother, rng)
    at_mother = pick_point(mother[k], rules.internal_point_prob, rng)
    at_father = pick_point(father[k], rules.internal_point_prob, rng)
    child = _with_tree(mother, k, replace(mother[k], at_mother, subtree(father[k], at_father)))
    return mother if _too_big(child, rules) else child


def mutation(parent: Trees, pset: PrimitiveSet, rules: Breeding, rng: random.Random) -> Trees:
    """Subtree mutation: a node of one tree replaced by a new grow tree (ECJ: depth 5);
    size rules as above."""
    k = _tree_index(parent, rng)
    at = pick_point(parent[k], rules.internal_point_prob, rng)
    new = grow(pset, rules.mutation_depth, rng, root_function=False)
    child = _with_tree(parent, k, replace(parent[k], at, new))
    return parent if _too_big(child, rules) else child


def breed(
    individuals: Sequence[Trees],
    fitnesses: Sequence[float],
    pset: PrimitiveSet,
    rules: Breeding,
    rng: random.Random,
    choose: Callable[[], int] | None = None,
) -> tuple[Trees, str, int | None]:
    """One child, the name of the operator that made it and, when the child is its parent
    unchanged (reproduction, or a child refused for its depth or size), that parent's index;
    parents by tournament on the fitness, or each the index ``choose()`` draws (NSGA-II's
    tournament: gp.engine.selection)."""
    total = rules.crossover_prob + rules.reproduction_prob + rules.mutation_prob
    draw = rng.random() * total
    sizes = [trees_size(t) for t in individuals] if rules.parsimony and choose is None else None

    def parent() -> int:
        if choose is not None:
            return choose()
        return tournament(fitnesses, rules.tournament_size, rng, sizes)

    if draw < rules.crossover_prob:
        mother = parent()
        child = crossover(individuals[mother], individuals[parent()], rules, rng)
        return child, "crossover", _copied(child, individuals, mother)
    if draw < rules.crossover_prob + rules.reproduction_prob:
        chosen = parent()
        return individuals[chosen], "reproduction", chosen
    chosen = parent()
    child = mutation(individuals[chosen], pset, rules, rng)
    return child, "mutation", _copied(child, individuals, chosen)


def _copied(child: Trees, individuals: Sequence[Trees], parent: int) -> int | None:
    """``parent`` if the operator gave the parent itself back (a refused child), else None:
    a child that merely equals its parent is new to ECJ and flies (docs/model.md §9)."""
    return parent if child is individuals[parent] else None


def replacement(population_size: int, rng: random.Random) -> int:
    """The member a child replaces: uniform at random (ECJ's steadystate.params)."""
    return rng.randrange(population_size)


def worst_of(fitnesses: Sequence[float], size: int, rng: random.Random) -> int:
    """The member a child replaces under ``replacement = "tournament-worst"``: the highest
    fitness of ``size`` drawn with replacement (ECJ's TournamentSelection with pick-worst);
    ties: the first drawn."""
    worst = rng.randrange(len(fitnesses))
    for _ in range(size - 1):
        contender = rng.randrange(len(fitnesses))
        if fitnesses[contender] > fitnesses[worst]:
            worst = contender
    return worst
