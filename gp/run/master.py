"""The master tournament at the end of a coevolution run (docs/model.md §9, Coevolution).

Every generation's champion of the raiders meets every one of the guards, each pair on
the same ``champion_trials`` trials (one seed for all: :func:`gp.engine.opponents.master_seed`),
so the matrix compares programs, not draws. ``master.csv`` holds one row a pair,
``master.png`` the two teams' matrices. Each side's champion is the generation champion
of the lowest mean fitness over its row (a raider against every guard) or column: the
one that did best against every opponent the run produced, not the one luckiest against
the opponents it happened to meet.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from gp.engine.coevolution import Encounter, EncounterEvaluator, flight_of
from gp.engine.opponents import master_seed
from gp.engine.population import Member
from gp.params import Params
from primitives.csv_text import csv_text

COLUMNS = (
    "raider_generation", "guard_generation", "raider_evaluation", "guard_evaluation",
    "raider_fitness", "guard_fitness", "failure",
)  # fmt: skip


@dataclass(frozen=True)
class Tournament:
    matrices: tuple[np.ndarray, np.ndarray]  # team t's fitness, [raider gen, guard gen]
    failures: list[str]  # a message for each pair that failed (its cells are NaN)

    def champion(self, side: int) -> int:
        """The generation whose champion did best on average against the other side's
        (ties: the earlier); failed pairs count as the worst."""
        matrix = np.nan_to_num(self.matrices[side], nan=np.inf)
        means = matrix.mean(axis=1 - side)
        return int(np.argmin(means))


def fly(params: Params, evaluator: EncounterEvaluator, champions: list[list[Member]]) -> Tournament:
    """Every raider champion against every guard champion, the pairs flown at once."""
    raiders, guards = champions
    seed = master_seed(params.seed)
    shape = (len(raiders), len(guards))
    with ThreadPoolExecutor(evaluator.threads or params.worker_count) as executor:
        futures = {
            (a, b): executor.submit(evaluator.fly, _encounter(params, raider, guard, seed,
                                                              a * len(guards) + b))
            for a, raider in enumerate(raiders)
            for b, guard in enumerate(guards)
        }  # fmt: skip
        flights = {pair: flight_of(future) for pair, future in futures.items()}
    matrices = (np.full(shape, np.nan), np.full(shape, np.nan))
    failures = []
    for (a, b), flight in flights.items():
        if flight.ok:
            matrices[0][a, b], matrices[1][a, b] = flight.fitness
        else:
            failures.append(f"raiders' {a} against guards' {b}: {flight.failure}")
    return Tournament(matrices, failures)


def ciao(tournament: Tournament) -> tuple[np.ndarray, np.ndarray]:
    """CIAO curves (Cliff & Miller's current individual against ancestral opponents), read
    from the master matrix: for each side, generation g's champion's mean fitness against
    the other side's champions of generations 0 … g (a failed pair counts as missing). A
    side that progresses falls; one that cycles rises again against what it once beat."""
    curves = []
    for side, matrix in enumerate(tournament.matrices):
        own = matrix if side == 0 else matrix.T  # [own generation, other's generation]
        curve = np.full(own.shape[0], np.nan)
        for g in range(own.shape[0]):
            ancestors = own[g, : min(g, own.shape[1] - 1) + 1]
            finite = ancestors[np.isfinite(ancestors)]
            curve[g] = finite.mean() if finite.size else np.nan
        curves.append(curve)
    return curves[0], curves[1]


CIAO_COLUMNS = ("generation", "raiders", "guards")


def ciao_table(curves: tuple[np.ndarray, np.ndarray]) -> str:
    """ciao.csv's text: a row a generation, each side's mean against its ancestors."""
    rows = []
    for g in range(max(len(c) for c in curves)):
        cells = [float(c[g]) if g < len(c) and np.isfinite(c[g]) else None for c in curves]
        rows.append({"generation": g, "raiders": cells[0], "guards": cells[1]})
    return csv_text(CIAO_COLUMNS, rows)


def _encounter(params: Params, raider: Member, guard: Member, seed: int, number: int) -> Encounter:
    trees = (raider.trees[0], guard.trees[0])
    return Encounter(trees, seed, params.champion_trials, "master", number)


def table(tournament: Tournament, champions: list[list[Member]]) -> str:
    """master.csv's text: one row a pair, raider generation first."""
    raiders, guards = champions
    rows = []
    for a, raider in enumerate(raiders):
        for b, guard in enumerate(guards):
            fitness = [float(m[a, b]) for m in tournament.matrices]
            failed = not all(np.isfinite(fitness))
            rows.append({
                "raider_generation": a, "guard_generation": b,
                "raider_evaluation": raider.evaluation, "guard_evaluation": guard.evaluation,
                "raider_fitness": None if failed else fitness[0],
                "guard_fitness": None if failed else fitness[1],
                "failure": "yes" if failed else "no",
            })  # fmt: skip
    return csv_text(COLUMNS, rows)
