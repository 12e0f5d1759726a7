"""A run's diversity, from evolution.csv's rows: distinct programs, novel children and when
the run converged.

No matplotlib here: ``gp report`` reads this as well as fitness.png's diversity panel.
The columns are ``program``, ``novel``, ``distinct`` and ``flew`` (gp.run.rundir); a run
older than them has no diversity, and :func:`read` then answers None.

The *window* is one population's worth of evaluations (``Params.total_population``, every
island's members counted). The share of novel children is taken over bred children only
(the rows after the initial population): the initial population is novel by construction.

Convergence: a run *converged at* the bred child ``e`` when, for ``e`` and every later
evaluation, fewer than :data:`THRESHOLD` (strictly) of the last window of bred children
ending there were novel, each such window full (``population`` children; so no run
converges before evaluation ``2 * population - 1``). It is the point from which the
trailing share drawn in fitness.png stays below the threshold to the end of the run: a
run whose share rises to the threshold again later has converged at a later point, or not
at all.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from gp.errors import GPError

COLUMNS = ("program", "novel", "distinct", "flew")  # of evolution.csv
THRESHOLD = 0.05  # share of novel children below which a run has converged

Rows = Sequence[Mapping[str, str | None]]  # evolution.csv's rows, as csv.DictReader gives


class Convergence(NamedTuple):
    """Where a run converged: the evaluation, and the population's distinct programs then."""

    evaluation: int
    distinct: int


@dataclass(frozen=True)
class Diversity:
    """The diversity columns of a run's rows, one entry per row."""

    evaluation: np.ndarray
    novel: np.ndarray  # 0 or 1
    distinct: np.ndarray
    flew: np.ndarray  # 0 or 1
    population: int  # the window, and the rows of the initial population

    def novel_share(self) -> np.ndarray:
        """For each bred child, the share of novel ones among it and the ``population - 1``
        bred children before it (fewer at the start)."""
        return trailing_mean(self.novel[self.population :], self.population)

    def converged(self) -> Convergence | None:
        """The point of convergence (see the module), or None if the run did not converge."""
        bred = self.novel[self.population :]
        window = self.population
        if len(bred) < window:
            return None
        sums = np.concatenate([[0], np.cumsum(bred)])
        counts = sums[window:] - sums[:-window]  # novel children of each full window
        # windows at least THRESHOLD novel (1 in 20 is: 5 % is not below 5 %)
        high = np.flatnonzero(counts >= THRESHOLD * window)
        first = 0 if len(high) == 0 else high[-1] + 1  # the first full window after the last high
        if first == len(counts):
            return None
        row = self.population + window - 1 + first  # the window's last child
        return Convergence(int(self.evaluation[row]), int(self.distinct[row]))


def read(rows: Rows, population: int) -> Diversity | None:
    """The diversity of ``rows`` (windows of ``population`` evaluations), or None if they
    lack its columns (a run older than them) or are empty."""
    if population < 1:
        raise ValueError(f"population must be at least 1, got {population}")
    if not rows or any(row.get(name) in (None, "") for row in rows for name in COLUMNS):
        return None
    return Diversity(
        evaluation=_integers(rows, "evaluation"),
        novel=_integers(rows, "novel"),
        distinct=_integers(rows, "distinct"),
        flew=_integers(rows, "flew"),
        population=population,
    )


def converged_at(rows: Rows, population: int) -> Convergence | None:
    """Where the run of ``rows`` converged (see the module), windows of ``population``
    evaluations; None if it did not, or if ``rows`` lack the diversity columns.

    >>> row = {"program": "p", "distinct": "1", "flew": "1"}
    >>> rows = [{**row, "evaluation": str(i), "novel": str(int(i < 4))} for i in range(8)]
    >>> converged_at(rows, 2)  # bred children 2 and 3 are novel, 4 to 7 are not
    Convergence(evaluation=5, distinct=1)
    """
    diversity = read(rows, population)
    return None if diversity is None else diversity.converged()


def trailing_mean(values: Sequence[float] | np.ndarray, window: int) -> np.ndarray:
    """The mean of each value and the ``window - 1`` before it (fewer at the start)."""
    sums = np.cumsum(np.concatenate([[0.0], np.asarray(values, dtype=float)]))
    ends = np.arange(1, len(sums))
    starts = np.maximum(ends - window, 0)
    return (sums[ends] - sums[starts]) / (ends - starts)


def _integers(rows: Rows, name: str) -> np.ndarray:
    try:
        return np.array([int(row[name] or "") for row in rows], dtype=int)
    except ValueError as exc:
        raise GPError(f"evolution.csv: {name} expected integers: {exc}") from None
