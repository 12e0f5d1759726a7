"""Whom a coevolving child meets (docs/model.md §9, Coevolution): the rules, with no state.

Two teams, raiders (side 0, role 0 of the guard mission) and guards (side 1, role 1), each
a population. A child of one side is flown against opponents of the other: its population's
current best (ECJ's *elite*) and ``opponent_k`` members drawn at random (ECJ's *current*
partners), as ``opponents`` says, plus the other side's ``hall_of_fame`` latest generation
champions (Rosin & Belew's hall of fame). Every draw comes from a numpy Generator seeded
by the run's seed, the side and the evaluation's number, so an opponent set is a function
of the run's parameters and the populations alone: nothing to checkpoint, the same on a
resume and on any worker.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gp.engine.jobs import SEED_RANGE
from gp.engine.tree import Trees

SIDES = ("raiders", "guards")  # side k is the guard mission's team (role) k
_SIDE_STREAM = 2**32 + 3  # SeedSequence words that no other seed of a run uses
_OPPONENT_STREAM = 2**32 + 5
_MASTER_STREAM = 2**32 + 7


@dataclass(frozen=True)
class Opponent:
    """One opponent of an evaluation: its trees and where it came from, for the record."""

    trees: Trees
    kind: str  # "elite", "random" or "hall"
    evaluation: int  # its evaluation on its own side (a hall member's: when it was judged)


def side_seed(run_seed: int, side: int) -> int:
    """The seed each side's evaluations are numbered from: the two sides fly distinct
    trials, both functions of the run's seed."""
    return _seed([run_seed, _SIDE_STREAM, side])


def master_seed(run_seed: int) -> int:
    """The ``simulate --seed`` of every pair of the master tournament: all pairs fly the
    same starts, so the matrix compares programs, not draws."""
    return _seed([run_seed, _MASTER_STREAM])


def _seed(words: list[int]) -> int:
    return int(np.random.SeedSequence(words).generate_state(1)[0]) % SEED_RANGE


def opponent_rng(run_seed: int, side: int, evaluation: int) -> np.random.Generator:
    """The generator of evaluation ``evaluation`` of ``side``'s opponent draws."""
    return np.random.default_rng([run_seed, _OPPONENT_STREAM, side, evaluation])


def choose(
    scheme: str,
    k: int,
    others: Sequence[tuple[Trees, float, int]],
    hall: Sequence[Opponent],
    rng: np.random.Generator,
    judged: bool = True,
) -> list[Opponent]:
    """The opponents of one evaluation among ``others`` (the other population: trees,
    fitness, evaluation of each member) and ``hall``. ``judged`` False: the other
    population is not evaluated yet (initialisation), so the elite's place goes to one
    more member drawn at random."""
    elite = scheme.startswith("elite")
    randoms = k if scheme != "elite" else 0
    if elite and not judged:
        elite, randoms = False, randoms + 1
    chosen = []
    if elite:
        best = min(range(len(others)), key=lambda i: (others[i][1], i))
        chosen.append(Opponent(others[best][0], "elite", others[best][2]))
    drawn = rng.choice(len(others), size=min(randoms, len(others)), replace=False)
    chosen += [Opponent(others[i][0], "random", others[i][2]) for i in sorted(drawn)]
    return chosen + list(hall)


def generation_end(inserted: int, population: int) -> bool:
    """Whether a side's ``inserted``-th insertion ends one of its generations: a
    steady-state generation is every ``population`` evaluations of that side."""
    return inserted > 0 and inserted % population == 0
