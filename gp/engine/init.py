"""Ramped half-and-half initialisation (docs/model.md §9; ECJ's HalfBuilder).

Each new tree draws its depth uniformly from [min_depth, max_depth] and is built by *full*
or *grow* with probability 0.5 each. Depth is counted in nodes, so a tree of depth 2 is a
function over terminals. As in Koza's grow, the root of an initial tree is always a function,
so every initial tree has a depth in [2, max_depth]; below the root, grow picks uniformly
among all functions and terminals, and any node at the depth limit is a terminal.
"""

from __future__ import annotations

import random

from gp.engine.tree import Tree, Trees, trees_size
from gp.errors import GPError
from primitives import FUNCTIONS, PrimitiveSet


def full(pset: PrimitiveSet, depth: int, rng: random.Random) -> Tree:
    """A tree whose every leaf is at exactly ``depth``."""
    if depth <= 1:
        return rng.choice(pset.terminals)
    name = rng.choice(pset.functions)
    return (name, *(full(pset, depth - 1, rng) for _ in range(FUNCTIONS[name].arity)))


def grow(pset: PrimitiveSet, depth: int, rng: random.Random, root_function: bool = True) -> Tree:
    """A tree of depth at most ``depth``; every node below the root is any primitive."""
    if depth <= 1:
        return rng.choice(pset.terminals)
    choices = pset.functions if root_function else pset.functions + pset.terminals
    name = rng.choice(choices)
    if name not in FUNCTIONS:
        return name
    arity = FUNCTIONS[name].arity
    return (name, *(grow(pset, depth - 1, rng, root_function=False) for _ in range(arity)))


def half_and_half(pset: PrimitiveSet, min_depth: int, max_depth: int, rng: random.Random) -> Tree:
    """One tree: a depth in [min_depth, max_depth], then full or grow at random."""
    tree_depth = rng.randint(min_depth, max_depth)
    if rng.random() < 0.5:
        return full(pset, tree_depth, rng)
    return grow(pset, tree_depth, rng)


def initial_population(
    pset: PrimitiveSet,
    count: int,
    min_depth: int,
    max_depth: int,
    rng: random.Random,
    redraws: int = 100,
    max_size: int = 0,
    trees: int = 1,
) -> list[Trees]:
    """``count`` individuals of ``trees`` trees each, drawn tree by tree; a duplicate of
    one already drawn, or one of more than ``max_size`` nodes in all (0: no limit), is
    redrawn up to ``redraws`` times. The size limit holds here too: oversized initial
    members, whose children the limit replaces by copies of them, took over the
    population."""

    def draw() -> Trees:
        return tuple(half_and_half(pset, min_depth, max_depth, rng) for _ in range(trees))

    individuals: list[Trees] = []
    seen: set[Trees] = set()
    for _ in range(count):
        individual = draw()
        for _ in range(redraws):
            if individual not in seen and (max_size == 0 or trees_size(individual) <= max_size):
                break
            individual = draw()
        if max_size and trees_size(individual) > max_size:
            what = "tree" if trees == 1 else f"individual of {trees} trees"
            raise GPError(
                f"max_size = {max_size}: no initial {what} of at most {max_size} nodes in "
                f"{redraws + 1} draws (depths {min_depth}-{max_depth}); expected a larger "
                "max_size or a smaller init_max_depth"
            )
        individuals.append(individual)
        seen.add(individual)
    return individuals
