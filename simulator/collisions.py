"""Continuous crash tests of SPEC §5 step 5: nothing passes through a solid or a vehicle.

For contact every vehicle is its cone's circumscribed sphere about the axis midpoint (its
position): radius ρ = √((h/2)² + r²) ≈ 0.412 for the SPEC's cone. A vehicle has crashed
when its segment p0→p1 of the step comes within ρ of a solid (the ground included); two
vehicles have crashed, both, when their closest approach during the step, each moving
linearly, is within 2ρ. Conservative: a crash is never missed, some near misses count.
"""

from __future__ import annotations

import numpy as np

from simulator.geometry import closest_static, swept_static_distance
from simulator.maps import WorldMap
from simulator.neighbours import kdtree


def static_hits(p0, p1, d0, alive, world: WorldMap, rho: float) -> tuple:
    """Which segments touch a solid, and each p1's distance to the solids (next step's d0).

    A segment can come nearer than its start only by its length, so the exact swept test
    runs only on the few vehicles whose start lies within ρ + length."""
    _, d1 = closest_static(p1, world)
    hits = d1 <= rho
    length = np.sqrt(np.einsum("ij,ij->i", p1 - p0, p1 - p0))
    near = alive & ~hits & (d0 - length <= rho)
    if near.any():
        hits[near] = swept_static_distance(p0[near], p1[near], world) <= rho
    return hits, d1


def closest_approach2(offset: np.ndarray, rel_vel: np.ndarray, dt: float) -> np.ndarray:
    """Least squared distance over t in [0, dt] of offset + rel_vel·t, row by row."""
    vv = np.einsum("...c,...c->...", rel_vel, rel_vel)
    ov = np.einsum("...c,...c->...", offset, rel_vel)
    t = np.clip(np.divide(-ov, vv, out=np.zeros_like(ov), where=vv > 0), 0.0, dt)
    gap = offset + rel_vel * t[..., None]
    return np.einsum("...c,...c->...", gap, gap)


def vehicle_hits_dense(nb, vel: np.ndarray, dt: float, contact: float, reach: float):
    """(K, n) crashed by contact with another live vehicle of the same trial."""
    near = nb.live_pairs & (nb.dist2 <= reach * reach)
    crashed = np.zeros(nb.live_pairs.shape[:2], bool)
    if near.any():
        k, i, j = np.nonzero(near)
        hit = closest_approach2(nb.diff[k, i, j], vel[k, j] - vel[k, i], dt) <= contact**2
        crashed[k[hit], i[hit]] = True
    return crashed


def vehicle_hits_tree(pos, alive, vel, dt: float, contact: float, reach: float):
    """The same as vehicle_hits_dense, candidates found by a k-d tree per trial."""
    crashed = np.zeros(alive.shape, bool)
    for k in range(pos.shape[0]):
        live = np.flatnonzero(alive[k])
        pairs = kdtree()(pos[k, live]).query_pairs(reach, output_type="ndarray")
        i, j = live[pairs[:, 0]], live[pairs[:, 1]]
        gap2 = closest_approach2(pos[k, j] - pos[k, i], vel[k, j] - vel[k, i], dt)
        hit = gap2 <= contact**2
        crashed[k, i[hit]] = True
        crashed[k, j[hit]] = True
    return crashed
