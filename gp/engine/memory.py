"""What a run remembers of every program it evaluated (docs/model.md §9): the archive that
``novel`` in evolution.csv, ``program_memory`` and the champion read.

A program is named by :func:`gp.engine.tree.program_id`. Its :class:`ProgramRecord` counts
its evaluations (every insertion of it, flown or not) and sums what its successful flights
gave: each flight is ``trials`` trials, so the mean over all its trials is the mean of its
flights' fitnesses. Sums, not running means, so that a resumed run adds the same floats in
the same order and stays bit for bit the uninterrupted one.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field


@dataclass
class ProgramRecord:
    first_evaluation: int  # the first evaluation of it that flew without failing; -1: none
    evaluations: int = 0  # insertions of it, flown or not
    flights: int = 0  # successful flights, `trials` trials each
    fitness_sum: float = 0.0
    objective_sums: list[float] = field(default_factory=list)
    last_seed: int = 0  # the seed of its latest flight

    @property
    def fitness(self) -> float:
        """The mean over every trial flown for it (only when it has flown)."""
        return self.fitness_sum / self.flights

    @property
    def objectives(self) -> tuple[float, ...]:
        return tuple(total / self.flights for total in self.objective_sums)


def add_flight(
    record: ProgramRecord, evaluation: int, seed: int, fitness: float, objectives: tuple
) -> None:
    """One successful flight of the program: its fitness and objectives summed in."""
    if record.flights == 0:
        record.first_evaluation = evaluation
        record.objective_sums = [0.0] * len(objectives)
    record.flights += 1
    record.fitness_sum += fitness
    for i, value in enumerate(objectives):
        record.objective_sums[i] += value
    record.last_seed = seed


def best_programs(programs: Mapping[str, ProgramRecord], count: int) -> list[str]:
    """The ``count`` programs of lowest in-run fitness (the mean over their flights) that
    flew; ties: the earlier first flight first."""
    flown = [name for name, record in programs.items() if record.flights > 0]
    flown.sort(key=lambda name: (programs[name].fitness, programs[name].first_evaluation))
    return flown[:count]
