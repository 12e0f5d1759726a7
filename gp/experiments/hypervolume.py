"""How much of the objective space a front covers: its hypervolume against a fixed
reference point, to judge a multi-objective run by its front as well as by its champion
(docs/model.md §10). Computed by moocore, which DEAP's own indicator calls.

Each objective is scaled onto [0, 1], 0 at an ideal point and 1 at the reference point,
minimised or maximised as its weight says (−1 or +1, DEAP's weights). The hypervolume is
the share of that unit box the points dominate: 0 when none is better than the reference
in every objective, 1 for a point at the ideal. The scaling changes every run's figure by
the same factor, so it changes no comparison; it makes the figure readable.

>>> hypervolume([(1.0, 8.0)], (-1.0, 1.0), reference=(2.0, 0.0), ideal=(0.0, 10.0))
0.4
>>> hypervolume([(1.0, 8.0), (3.0, 9.0)], (-1.0, 1.0), reference=(2.0, 0.0), ideal=(0.0, 10.0))
0.4
"""

from __future__ import annotations

from collections.abc import Sequence

import moocore
import numpy as np


def hypervolume(
    points: Sequence[Sequence[float]],
    weights: Sequence[float],
    reference: Sequence[float],
    ideal: Sequence[float],
) -> float:
    """The share of the box between ``ideal`` and ``reference`` that ``points`` dominate;
    ValueError for points, weights or corners of other lengths, a weight other than ±1,
    an ideal that is not better than the reference in every objective, or a point that is
    not finite or is better than the ideal (which must bound every point)."""
    n = len(weights)
    if len(reference) != n or len(ideal) != n or any(len(p) != n for p in points):
        raise ValueError(
            f"expected {n} objectives in every point, the reference and the ideal, got "
            f"{sorted({len(p) for p in points})}, {len(reference)} and {len(ideal)}"
        )
    if any(w not in (-1.0, 1.0) for w in weights):
        raise ValueError(f"weights: expected -1 (minimised) or +1 (maximised), got {weights}")
    top, bottom = np.asarray(ideal, float), np.asarray(reference, float)
    if not np.all((bottom - top) * np.asarray(weights, float) < 0):
        raise ValueError(
            f"expected an ideal {tuple(ideal)} better than the reference {tuple(reference)} "
            f"in every objective (weights {tuple(weights)})"
        )
    if not len(points):
        return 0.0
    values = np.asarray(points, float)
    if not np.isfinite(values).all():
        raise ValueError(
            f"expected finite objectives, got {values[~np.isfinite(values).all(1)][0]}"
        )
    scaled = (values - top) / (bottom - top)
    if (scaled < 0).any():  # beyond the ideal: the ideal is no bound, the share no share
        raise ValueError(
            f"expected points no better than the ideal {tuple(ideal)}, got "
            f"{tuple(values[(scaled < 0).any(1)][0].tolist())}"
        )
    return float(moocore.hypervolume(scaled, ref=np.ones(n)))
