"""Contact of reference: alternating projections, an unrelated method to kernels/contact.py.

For two closed convex sets A and B, x ← P_A(P_B(x)) converges to a point of A nearest B
(Cheney and Goldstein 1959; here with momentum, ``_accelerated_step``); for any x of A,
|x − P_B(x)| is an upper bound of their distance, and the plane normal to x − P_B(x) gives
a lower bound through the shapes' support functions. The
walk goes on until the bounds settle the question: the distance to 1e-12, or whether the
shapes touch (within ``TOUCH``). Every shape here has a closed-form projection: a solid
cone is a solid of revolution, so the point of it nearest x lies in the half-plane through
the axis and x, where the cone is the triangle 0 ≤ ρ ≤ r·(1 − s/H) (s along the axis from
the base, ρ the distance from it). Slow, and exact: the oracle of the GJK kernels.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

TOUCH = 1e-9  # as kernels/contact.py
MAX_ROUNDS = 50_000
SETTLED = 1e-12


@dataclass(frozen=True)
class Shapes:
    """Rows of one kind of convex shape. ``project(x, rows)`` is the nearest point of shape
    rows[k] to x[k]; ``support(d, rows)`` is max over shape rows[k] of d[k]·x."""

    project: Callable[[np.ndarray, np.ndarray], np.ndarray]
    support: Callable[[np.ndarray, np.ndarray], np.ndarray]
    inner: np.ndarray  # a point of each shape, (m, 3)


def cones(tip: np.ndarray, base: np.ndarray, radius: np.ndarray | float) -> Shapes:
    radius = np.broadcast_to(np.asarray(radius, float), tip.shape[:-1])
    axis = tip - base
    height = np.linalg.norm(axis, axis=-1)
    unit = axis / height[..., None]

    def project(x: np.ndarray, k: np.ndarray) -> np.ndarray:
        rel = x - base[k]
        s = _dot(rel, unit[k])
        radial = rel - s[..., None] * unit[k]
        rho = np.linalg.norm(radial, axis=-1)
        out = np.divide(radial, rho[..., None], out=np.zeros_like(radial), where=rho[..., None] > 0)
        s2, rho2 = _nearest_in_triangle(s, rho, height[k], radius[k])
        return base[k] + s2[..., None] * unit[k] + rho2[..., None] * out

    def support(d: np.ndarray, k: np.ndarray) -> np.ndarray:
        side = d - _dot(d, unit[k])[..., None] * unit[k]
        rim = _dot(d, base[k]) + radius[k] * np.linalg.norm(side, axis=-1)
        return np.maximum(_dot(d, tip[k]), rim)

    return Shapes(project, support, (tip + base) / 2)


def boxes(lo: np.ndarray, hi: np.ndarray) -> Shapes:
    return Shapes(
        lambda x, k: np.clip(x, lo[k], hi[k]),
        lambda d, k: np.maximum(d * lo[k], d * hi[k]).sum(axis=-1),
        (lo + hi) / 2,
    )


def balls(centre: np.ndarray, radius: np.ndarray | float) -> Shapes:
    radius = np.broadcast_to(np.asarray(radius, float), centre.shape[:-1])

    def project(x: np.ndarray, k: np.ndarray) -> np.ndarray:
        offset = x - centre[k]
        size = np.linalg.norm(offset, axis=-1, keepdims=True)
        r = radius[k][..., None]
        return centre[k] + offset * np.divide(r, size, out=np.ones_like(size), where=size > r)

    def support(d: np.ndarray, k: np.ndarray) -> np.ndarray:
        return _dot(d, centre[k]) + radius[k] * np.linalg.norm(d, axis=-1)

    return Shapes(project, support, centre)


def bounds(a: Shapes, b: Shapes, touch_only: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the distance between A and B, row by row: within 1e-12 of
    each other, or (``touch_only``) just far enough apart to tell whether they touch. Rows
    leave the walk once settled."""
    m = len(a.inner)
    lower, upper = np.zeros(m), np.full(m, np.inf)
    rows = np.arange(m)
    x = a.project(b.inner, rows)
    previous, last_gap, t = x.copy(), np.full(m, np.inf), np.ones(m)
    for _ in range(MAX_ROUNDS):
        y = b.project(x, rows)
        gap = x - y
        size = np.linalg.norm(gap, axis=-1)
        upper[rows] = np.minimum(upper[rows], size)
        lower[rows] = np.maximum(lower[rows], _separation(a, b, gap, rows))
        if touch_only:
            done = (upper[rows] <= TOUCH) | (lower[rows] > TOUCH)
        else:
            done = upper[rows] - lower[rows] <= SETTLED
        keep = ~done
        rows, x, y, previous = rows[keep], x[keep], y[keep], previous[keep]
        size, last_gap, t = size[keep], last_gap[keep], t[keep]
        if not len(rows):
            break
        x, previous, t = _accelerated_step(a, b, rows, x, previous, t, size > last_gap)
        last_gap = size
    return lower, upper


def _accelerated_step(
    a: Shapes,
    b: Shapes,
    rows: np.ndarray,
    x: np.ndarray,
    previous: np.ndarray,
    t: np.ndarray,
    worse: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The next point of A: x ← P_A(P_B(z)) from z = x + momentum (Beck and Teboulle's
    FISTA on ½ d_B(x)² over A, whose gradient step is exactly that), the momentum dropped
    where the gap grew (O'Donoghue and Candès's restart). Plain alternating projections
    crawl where the shapes meet at a grazing angle (50,000 rounds left a 1.2e-3-deep
    cone–box contact 9e-6 apart); the bounds stay proofs whatever x is, since x lies in A."""
    t = np.where(worse, 1.0, t)
    t_next = (1 + np.sqrt(1 + 4 * t * t)) / 2
    z = x + ((t - 1) / t_next)[:, None] * (x - previous)
    return a.project(b.project(z, rows), rows), x, t_next


def distance(a: Shapes, b: Shapes) -> np.ndarray:
    lower, upper = bounds(a, b)
    return (lower + upper) / 2


def touching(a: Shapes, b: Shapes) -> np.ndarray:
    return bounds(a, b, touch_only=True)[1] <= TOUCH


def _separation(a: Shapes, b: Shapes, e: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """min over A of e·x − max over B of e·x, for unit e: a plane's proof of the gap."""
    size = np.linalg.norm(e, axis=-1, keepdims=True)
    unit = np.divide(e, size, out=np.zeros_like(e), where=size > 0)
    return np.maximum(-a.support(-unit, rows) - b.support(unit, rows), 0.0)


def _nearest_in_triangle(
    s: np.ndarray, rho: np.ndarray, height: np.ndarray, r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Nearest point of the meridian triangle (0, 0), (0, r), (H, 0) to (s, ρ ≥ 0): the
    point itself inside, else the nearest point of its three edges."""
    inside = (s >= 0) & (rho * height <= r * (height - s))
    edges = (((0.0, 0.0), (0.0, 1.0)), ((0.0, 1.0), (1.0, 0.0)), ((0.0, 0.0), (1.0, 0.0)))
    best_s, best_rho, best_d = s.copy(), rho.copy(), np.full(s.shape, np.inf)
    for (s0, q0), (s1, q1) in edges:  # in units of (H, r)
        a_s, a_q = s0 * height, q0 * r
        d_s, d_q = (s1 - s0) * height, (q1 - q0) * r
        t = np.clip(((s - a_s) * d_s + (rho - a_q) * d_q) / (d_s**2 + d_q**2), 0, 1)
        cs, cq = a_s + t * d_s, a_q + t * d_q
        gap = (s - cs) ** 2 + (rho - cq) ** 2
        nearer = gap < best_d
        best_s, best_rho = np.where(nearer, cs, best_s), np.where(nearer, cq, best_rho)
        best_d = np.where(nearer, gap, best_d)
    return np.where(inside, s, best_s), np.where(inside, rho, best_rho)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...c,...c->...", a, b)
