"""Bar charts of a comparison (the thesis's Figures 18–22): one chart per measure.

Configurations along the x axis, one bar per controller, error bars of one (sample)
standard deviation. Drawn with matplotlib's Agg backend, so no display is needed, and
rendered to PNG bytes without a timestamp, so the same numbers give the same file.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from gp.experiments.compare import Comparison  # noqa: E402
from gp.experiments.stats import (  # noqa: E402
    HIGHER_IS_BETTER,
    MEASURES,
    NEITHER_BETTER,
    measures_in,
)
from primitives.png import png_bytes  # noqa: E402


def bar_charts(comparison: Comparison, descriptions: list[dict]) -> dict[str, bytes]:
    """Each measure's chart as PNG bytes, keyed by the measure."""
    measures = measures_in(descriptions)
    return {measure: bar_chart(comparison, descriptions, measure) for measure in measures}


def bar_chart(comparison: Comparison, descriptions: list[dict], measure: str) -> bytes:
    """One measure's means by configuration, a bar per controller with ±1 std."""
    rows = {
        (r["controller"], r["configuration"]): r for r in descriptions if r["measure"] == measure
    }
    names = [g.name for g in comparison.configurations]
    labels = [c.label for c in comparison.controllers]
    width = 0.8 / len(labels)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(max(6.0, 1.6 * len(names) + 2), 4.5), dpi=100)
    missing = {"mean": np.nan, "std": np.nan}  # a configuration without it (a guard measure)
    for i, label in enumerate(labels):
        means = [rows.get((label, name), missing)["mean"] for name in names]
        stds = [np.nan_to_num(rows.get((label, name), missing)["std"]) for name in names]
        offset = (i - (len(labels) - 1) / 2) * width
        ax.bar(x + offset, means, width, yerr=stds, capsize=4, label=label)
    _decorate(ax, names, measure, comparison.trials)
    fig.tight_layout()
    return _png(fig)


def _decorate(ax: Axes, names: list[str], measure: str, trials: int) -> None:
    ax.set_xticks(np.arange(len(names)), names)
    better = "higher" if measure in HIGHER_IS_BETTER else "lower"
    judged = "" if measure in NEITHER_BETTER else f" ({better} is better)"
    ax.set_ylabel(f"mean {MEASURES[measure]}{judged}")
    ax.set_title(f"{MEASURES[measure].capitalize()} by configuration ({trials} trials, ±1 std)")
    ax.set_ylim(bottom=0)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(title="controller")


def _png(fig: Figure) -> bytes:
    png = png_bytes(fig)
    plt.close(fig)
    return png


def runs_chart(curves: dict[int, tuple[list[int], list[float]]]) -> bytes:
    """Best-so-far fitness against evaluations for every run (thin) and their mean (bold)."""
    fig, ax = plt.subplots(figsize=(7.5, 4.5), dpi=100)
    for i, (run, (evaluations, best)) in enumerate(sorted(curves.items())):
        label = f"run {run}" if len(curves) <= 10 else ("runs" if i == 0 else None)
        ax.plot(evaluations, best, drawstyle="steps-post", linewidth=0.8, alpha=0.7, label=label)
    length = min(len(best) for _, best in curves.values())
    evaluations = next(iter(curves.values()))[0][:length]
    mean = np.mean([best[:length] for _, best in curves.values()], axis=0)
    ax.plot(evaluations, mean, drawstyle="steps-post", color="black", linewidth=2, label="mean")
    if all(min(best) > 0 for _, best in curves.values()):
        ax.set_yscale("log")  # early best-so-far values can be orders of magnitude worse
    ax.set_xlabel("evaluation")
    ax.set_ylabel("best-so-far fitness (lower is better)")
    ax.set_title(f"Best so far in {len(curves)} independent runs")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return _png(fig)
