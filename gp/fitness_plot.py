"""fitness.png: best so far and population mean over evaluations (thesis Figures 16–17)."""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402


def plot_fitness(evolution_csv: Path, out: Path, title: str = "") -> None:
    with open(evolution_csv, newline="") as handle:
        rows = list(csv.DictReader(handle))
    evaluations = [int(r["evaluation"]) for r in rows]
    figure, axes = plt.subplots(figsize=(7, 4.2))
    for column, label in (("population_mean", "population mean"), ("best_so_far", "best so far")):
        axes.plot(evaluations, [float(r[column]) for r in rows], label=label)
    if all(float(r["population_mean"]) > 0 for r in rows):
        axes.set_yscale("log")  # failed evaluations (worst fitness) would flatten a linear axis
    axes.set_xlabel("evaluation")
    axes.set_ylabel("fitness (lower is better)")
    axes.set_title(title)
    axes.legend()
    figure.tight_layout()
    figure.savefig(out, dpi=100)
    plt.close(figure)
