"""fitness.png: a run's progress (the thesis's Figures 16–17), drawn from evolution.csv.

The top panel shows the best so far and the population mean against evaluations (log
scale when every value is positive; with several islands both are over all islands
together: the best of any island so far, the mean of every member); the middle one the
mean size and depth of the last population's worth of evaluations (bloat); the bottom one
the population's diversity (:mod:`gp.plots.diversity`): its distinct programs (left axis)
and the share of novel children among the last population's worth of bred children (right
axis), a dashed vertical line marking where the run converged, if it did. A run older
than the diversity columns has no bottom panel. Dotted lines mark the pseudo-generations
(one population's worth of evaluations each, every island's members counted). ``gp
evolve`` redraws it as the run goes (at most every ``gp.run.runner.PLOT_SECONDS``, and so
that redrawing takes at most ``gp.run.runner.PLOT_SHARE`` of the run's time), and ``gp
report`` on demand; it is replaced atomically.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from gp.plots import diversity
from gp.plots.diversity import THRESHOLD, Convergence, Diversity, trailing_mean
from primitives.png import png_bytes

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.lines import Line2D


def plot_fitness(evolution_csv: Path, population: int, title: str = "") -> bytes:
    """The picture of the rows in ``evolution_csv``, as PNG bytes."""
    with open(evolution_csv, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return png_bytes(fitness_figure(rows, population, title))


def fitness_figure(rows: list[dict], population: int, title: str = "") -> Figure:
    """The figure of evolution.csv's ``rows``: two panels, three with the diversity columns."""
    x = np.array([int(r["evaluation"]) for r in rows])
    seen = diversity.read(rows, population)
    panels = 2 if seen is None else 3
    figure = Figure(figsize=(8, 6.5 if seen is None else 8.5), dpi=100)
    FigureCanvasAgg(figure)
    axes = figure.subplots(panels, 1, sharex=True, height_ratios=(3, 2, 2)[:panels])
    _fitness(axes[0], x, rows)
    _bloat(axes[1], x, rows, population)
    converged = None if seen is None else seen.converged()
    if seen is not None:
        _diversity(axes[2], seen, converged)
    for panel in axes:
        _generations(panel, len(rows), population)
    if converged is not None:  # the diversity panel draws its own, named in its legend
        for panel in axes[:2]:
            _converged(panel, converged)
    axes[0].set_title(f"{title}: {len(rows)} evaluations" if title else "")
    axes[-1].set_xlabel("evaluation (dotted: pseudo-generations of population size)")
    if seen is None:
        figure.subplots_adjust(left=0.1, right=0.97, top=0.95, bottom=0.08, hspace=0.06)
    else:  # room for the right axis of the share of novel children
        figure.subplots_adjust(left=0.1, right=0.9, top=0.96, bottom=0.06, hspace=0.06)
    return figure


def plot_sides(sides: dict[str, Path], population: int, title: str = "") -> bytes:
    """A coevolution run's two fitness curves (gp coevolve): a panel per side of the best
    so far and the population mean against that side's evaluations, as PNG bytes."""
    figure = Figure(figsize=(8, 3.2 * len(sides)), dpi=100)
    FigureCanvasAgg(figure)
    axes = np.atleast_1d(figure.subplots(len(sides), 1, sharex=True))
    for panel, (name, path) in zip(axes, sides.items(), strict=True):
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
        _fitness(panel, np.array([int(r["evaluation"]) for r in rows]), rows)
        _generations(panel, len(rows), population)
        panel.set_title(f"{name}: {len(rows)} evaluations", fontsize="medium")
    figure.suptitle(title)
    axes[-1].set_xlabel("evaluation of the side (dotted: its generations)")
    figure.tight_layout()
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


def _diversity(axes: Axes, seen: Diversity, converged: Convergence | None) -> None:
    lines = axes.plot(seen.evaluation, seen.distinct, color="tab:blue", label="distinct")
    axes.set_ylim(0, seen.population * 1.05)  # the most a population can hold
    axes.set_ylabel("distinct programs")
    axes.grid(alpha=0.3)
    share = axes.twinx()
    lines += share.plot(
        seen.evaluation[seen.population :],
        seen.novel_share(),
        color="tab:orange",
        label=f"novel children (last {seen.population}; dashed: {THRESHOLD:.0%})",
    )
    share.axhline(THRESHOLD, color="tab:orange", linestyle="--", linewidth=0.8)
    share.set_ylim(0, 1)
    share.set_ylabel("share novel")
    if converged is not None:
        lines.append(_converged(axes, converged, f"converged (evaluation {converged.evaluation})"))
    axes.legend(handles=lines, loc="lower left", fontsize="small")


def _converged(axes: Axes, point: Convergence, label: str = "_nolegend_") -> Line2D:
    return axes.axvline(point.evaluation, color="tab:red", linestyle="--", label=label)


def _generations(axes: Axes, evaluations: int, population: int) -> None:
    # one collection, the height of the axes: a line each (axvline) took most of a redraw
    marks = np.arange(population, evaluations, population) - 0.5
    spans = axes.get_xaxis_transform()  # x in evaluations, y from the bottom (0) to the top (1)
    axes.vlines(marks, 0, 1, transform=spans, colors="grey", linestyles=":", linewidths=0.8)
