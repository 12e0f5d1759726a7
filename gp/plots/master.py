"""master.png: the master tournament's matrix, every generation's champion of the raiders
against every one of the guards, as two heat maps (each team's fitness, lower is better)."""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from primitives.png import png_bytes

TEAMS = ("raiders", "guards")


def plot_master(matrices: tuple[np.ndarray, np.ndarray], title: str) -> bytes:
    """PNG bytes: ``matrices[t][a, b]`` the fitness of team t when the raiders' champion of
    generation a meets the guards' of generation b (NaN: that encounter failed)."""
    figure = Figure(figsize=(10, 4.4), dpi=80)
    FigureCanvasAgg(figure)
    for index, (team, matrix) in enumerate(zip(TEAMS, matrices, strict=True)):
        axes = figure.add_subplot(1, 2, index + 1)
        # a perfect raid or guard scores 0 and figures span decades: a log scale, 0 shown
        # at the smallest positive figure's colour
        positive = matrix[np.isfinite(matrix) & (matrix > 0)]
        low = float(positive.min()) if positive.size else 1.0
        high = max(float(positive.max()) if positive.size else 1.0, low * 1.0001)
        shown = np.where(np.isfinite(matrix), np.maximum(matrix, low), np.nan)
        image = axes.imshow(shown, origin="lower", cmap="viridis_r", aspect="auto",
                            norm=LogNorm(low, high))  # fmt: skip
        figure.colorbar(image, ax=axes, label=f"{team}' fitness (lower is better)")
        axes.set_xlabel("guards' champion of generation")
        axes.set_ylabel("raiders' champion of generation")
        axes.set_title(f"{team}' fitness")
    figure.suptitle(title)
    figure.tight_layout()
    return png_bytes(figure, title)


def plot_ciao(curves: tuple[np.ndarray, np.ndarray], title: str) -> bytes:
    """PNG bytes: each side's CIAO curve (gp.run.master.ciao), generation by generation."""
    figure = Figure(figsize=(6.4, 4.0), dpi=80)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot(1, 1, 1)
    for team, curve in zip(TEAMS, curves, strict=True):
        axes.plot(np.arange(len(curve)), curve, marker="o", label=team)
    axes.set_xlabel("champion of generation")
    axes.set_ylabel("mean fitness against the other's champions\nof that generation and before")
    axes.legend()
    figure.suptitle(title)
    figure.tight_layout()
    return png_bytes(figure, title)
