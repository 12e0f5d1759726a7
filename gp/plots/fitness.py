"""fitness.png: a run's progress (the thesis's Figures 16–17), drawn from evolution.csv.

The top panel shows the best so far and the population mean against evaluations (log
scale when every value is positive; with several islands both are over all islands
together: the best of any island so far, the mean of every member); the bottom one the
mean size and depth of the last population's worth of evaluations (bloat). Dotted lines
mark the pseudo-generations (one population's worth of evaluations each, every island's
members counted). ``gp evolve`` redraws it as the run goes (at most every
``gp.run.runner.PLOT_SECONDS``, and so that redrawing takes at most
``gp.run.runner.PLOT_SHARE`` of the run's time), and ``gp report`` on demand; it is
replaced atomically.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from primitives.png import png_bytes

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def plot_fitness(evolution_csv: Path, population: int, title: str = "") -> bytes:
    """The picture of the rows in ``evolution_csv``, as PNG bytes."""
    with open(evolution_csv, newline="") as handle:
        rows = list(csv.DictReader(handle))
    x = np.array([int(r["evaluation"]) for r in rows])
    figure = Figure(figsize=(8, 6.5), dpi=100)
    FigureCanvasAgg(figure)
    top, bottom = figure.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    _fitness(top, x, rows)
    _bloat(bottom, x, rows, population)
    for axes in (top, bottom):
        _generations(axes, len(rows), population)
    top.set_title(f"{title}: {len(rows)} evaluations" if title else "")
    bottom.set_xlabel("evaluation (dotted: pseudo-generations of population size)")
    figure.subplots_adjust(left=0.1, right=0.97, top=0.95, bottom=0.08, hspace=0.06)
    return png_bytes(figure)


def _fitness(axes: Axes, x: np.ndarray, rows: list[dict]) -> None:
    where = " (all islands)" if any(r.get("island", "0") not in ("0", "") for r in rows) else ""
    for column, label in (("population_mean", "population mean"), ("best_so_far", "best so far")):
        axes.plot(x, [float(r[column]) for r in rows], label=label + where)
    if rows and all(float(r["population_mean"]) > 0 for r in rows):
        axes.set_yscale("log")  # failed evaluations (worst fitness) would flatten a linear axis
    axes.set_ylabel("fitness (lower is better)")
    axes.legend(loc="upper right")
    axes.grid(alpha=0.3)


def _bloat(axes: Axes, x: np.ndarray, rows: list[dict], population: int) -> None:
    for column, colour in (("size", "tab:green"), ("depth", "tab:purple")):
        values = np.array([float(r[column]) for r in rows])
        axes.plot(x, trailing_mean(values, population), color=colour, label=f"mean {column}")
    axes.set_ylabel("nodes / levels")
    axes.legend(loc="upper left", title=f"last {population} evaluations", fontsize="small")
    axes.grid(alpha=0.3)


def trailing_mean(values: np.ndarray, window: int) -> np.ndarray:
    """The mean of each value and the ``window - 1`` before it (fewer at the start)."""
    sums = np.cumsum(np.concatenate([[0.0], values]))
    ends = np.arange(1, len(values) + 1)
    starts = np.maximum(ends - window, 0)
    return (sums[ends] - sums[starts]) / (ends - starts)


def _generations(axes: Axes, evaluations: int, population: int) -> None:
    for mark in range(population, evaluations, population):
        axes.axvline(mark - 0.5, color="grey", linestyle=":", linewidth=0.8)
