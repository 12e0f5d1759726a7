"""front.png: every pair of objectives of a run's final population, its front highlighted."""

from __future__ import annotations

from itertools import combinations
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from gp.engine.objectives import CATALOGUE, NAMES
from primitives.png import png_bytes

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from gp.engine.population import Member

LABELS = {
    "crashes": "crashes",
    "center_dist": "C, distance to centre",
    "target_dist": "D, distance to target",
    "targets_reached": "targets reached",
    "fuel": "fuel, Σ‖a‖·dt",
    "completion_time": "completion time",
    "unseen": "U, unseen share summed",
    "coverage": "share of cells seen",
}


def plot_front(
    members: list[Member],
    front: list[Member],
    run: Path,
    failed: float,
    population: int | None = None,
    islands: int = 1,
    names: tuple[str, ...] = NAMES,
) -> bytes:
    """PNG bytes: a panel per pair of objectives (mean per trial of an evaluation) of
    ``members``, the distinct members of a final population of ``population`` (default:
    as many) over ``islands``; members whose evaluation failed (fitness ``failed``) are
    left out, as their objectives are only placeholders. The title is also the PNG's."""
    flown = [m for m in members if m.fitness < failed] or members
    title = front_title(run.name, population or len(members), islands, len(members),
                        len(flown), len(front))  # fmt: skip
    members = flown
    pairs = list(combinations(range(len(names)), 2))
    across = min(3, len(pairs))
    down = -(-len(pairs) // across)
    figure = Figure(figsize=(4 * across, 3.75 * down), dpi=80)
    FigureCanvasAgg(figure)
    grid = np.atleast_1d(figure.subplots(down, across))
    best = min(members, key=lambda m: (m.fitness, m.evaluation))
    for axes, (x, y) in zip(grid.flat, pairs, strict=False):
        _panel(axes, members, front, best, x, y, names)
    for axes in grid.flat[len(pairs) :]:
        axes.set_visible(False)
    grid.flat[0].legend(fontsize="small", loc="best")
    figure.suptitle(title)
    figure.tight_layout()
    return png_bytes(figure, title)


def front_title(
    name: str, population: int, islands: int, distinct: int, drawn: int, front: int
) -> str:
    """The members counted as a reader counts them: a migrant is a member of two islands
    but one point, and a failed member is no point at all.

    >>> front_title("run", 30, 2, 19, 19, 7).splitlines()[0]
    'run: final population of 30 members on 2 islands, 19 distinct (a migrant counts once)'
    """
    parts = [f"{population} members" + (f" on {islands} islands" if islands > 1 else "")]
    if distinct != population:
        parts.append(f"{distinct} distinct (a migrant counts once)")
    if drawn != distinct:
        parts.append(f"{distinct - drawn} failed, not drawn")
    return (
        f"{name}: final population of {', '.join(parts)}\n"
        f"its non-dominated front: {front}; means over each evaluation's trials"
    )


def _panel(axes: Axes, members: list[Member], front: list[Member], best: Member, x: int,
           y: int, names: tuple[str, ...]) -> None:  # fmt: skip
    chosen = {id(m) for m in front}
    others = [m for m in members if id(m) not in chosen]
    axes.scatter(*_xy(others, x, y), s=14, color="0.7", label="population")
    axes.scatter(*_xy(front, x, y), s=22, color="tab:red", label="front")
    axes.scatter(*_xy([best], x, y), s=120, marker="*", color="tab:blue",
                 label="best fitness")  # fmt: skip
    axes.set_xlabel(_label(names[x]))
    axes.set_ylabel(_label(names[y]))
    axes.grid(alpha=0.3)


def _xy(members: list[Member], x: int, y: int) -> tuple[list[float], list[float]]:
    return [m.objectives[x] for m in members], [m.objectives[y] for m in members]


def _label(name: str) -> str:
    better = "higher" if CATALOGUE[name] > 0 else "lower"
    return f"{LABELS[name]} ({better} is better)"
