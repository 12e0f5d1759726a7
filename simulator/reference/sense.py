"""The senses of reference, from dense n × n tables in numpy (kernels/sense.py's oracle).

The pair list is not used: every pair of each trial is measured here, so the kernels' pair
search is tested too. Sets are the other live vehicles within the sensor radius (≤), the
away set closer than r_crowded (<), the closer set farther than r_isolated (>), the same
for d_min and d_comfort (centerVector's sign is sensing.center_sign); means are zero for an
empty set; the nearest neighbour among equals is the lowest index; getClosestObstacle is the
nearest solid's position (or nearest point) less own, within the sensor radius (each
vehicle's own, where the roles' sensors differ: a vehicle may then see one that does not
see it); getClosestOtherRole is the nearest among those of another role, and so is
getClosestEnemy on a guard mission, where the other senses see only the own role (team);
getTargetPosition is the aim less own position, getNearestUnseen reference/mission.py's.
"""

from __future__ import annotations

import numpy as np

from simulator.inputs import Scoring, Sensing, Solids, State
from simulator.kernels.sense import SENSE_ROWS
from simulator.reference.geometry import closest_static
from simulator.reference.mission import nearest_unseen

_ROW = {name: row for row, name in enumerate(SENSE_ROWS)}


def sense_all(
    state: State,
    scoring: Scoring,
    sensing: Sensing,
    solids: Solids,
    wants: np.ndarray,
    first: np.ndarray,
    second: np.ndarray,
    out: np.ndarray,
) -> None:
    """out[s] (rows, 3) for each sense s of SENSE_ROWS with wants[s], as the kernel."""
    pos, vel, alive = state.pos, state.vel, state.alive
    n = alive.shape[1]
    diff = pos[:, None, :, :] - pos[:, :, None, :]  # [k, i, j] = p_j − p_i
    d2 = np.einsum("kijc,kijc->kij", diff, diff)
    live = alive[:, None, :] & alive[:, :, None] & ~np.eye(n, dtype=bool)
    radius = sensing.radii if len(sensing.radii) else np.full(n, sensing.radius)  # vehicle i's
    seen = live & (d2 <= (radius**2)[None, :, None])  # [k, i, j]: i senses j
    other = _other_role(sensing, n)
    mask = seen & ~other if sensing.within_team else seen  # a guard mission: its own team
    speed = np.linalg.norm(vel, axis=2, keepdims=True)
    values = {
        "getAvgVelocity": _mean(mask, vel)[0],
        "getCenterNeighbors": _towards(mask, pos),
        "myClosestNeighbor": _closest(mask, d2, diff),
        "getAwayVector": -_towards(mask & (d2 < sensing.r_crowded**2), pos),
        "getCloserVector": _towards(mask & (d2 > sensing.r_isolated**2), pos),
        "getAvgHeading": _mean(mask, vel / speed)[0],
        "avoidVector": -_towards(mask & (d2 < sensing.d_min**2), pos),
        "centerVector": sensing.center_sign * _towards(mask & (d2 > sensing.d_comfort**2), pos),
        "getClosestOtherRole": _closest(seen & other, d2, diff),
        "getClosestEnemy": _closest(seen & other, d2, diff),  # the other team's: its role
    }
    flat = pos.reshape(-1, 3)
    near, dist, which = closest_static(flat, solids)
    if sensing.obstacle_position and len(solids.position):  # the solid's, not its nearest point
        near = solids.position[which]
    within = dist <= np.tile(radius, len(alive))
    values["getClosestObstacle"] = np.where(within[:, None], near - flat, 0.0)
    values["getTargetPosition"] = state.aim - pos
    values["getNearestUnseen"] = nearest_unseen(state, scoring.recon)
    for name, row in _ROW.items():
        if wants[row]:
            out[row] = values[name].reshape(-1, 3)


def _mean(mask: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    weights = mask.astype(float)
    count = weights.sum(axis=2)
    return (weights @ values) / np.maximum(count, 1.0)[..., None], count > 0


def _towards(mask: np.ndarray, pos: np.ndarray) -> np.ndarray:
    """Mean of (other − own) over the set, zero where it is empty."""
    mean, some = _mean(mask, pos)
    return np.where(some[..., None], mean - pos, 0.0)


def _other_role(sensing: Sensing, n: int) -> np.ndarray:
    """[i, j]: vehicles i and j are of different roles (none are, without roles)."""
    if len(sensing.roles) == 0:
        return np.zeros((n, n), bool)
    return sensing.roles[:, None] != sensing.roles[None, :]


def _closest(mask: np.ndarray, d2: np.ndarray, diff: np.ndarray) -> np.ndarray:
    nearest = np.where(mask, d2, np.inf).argmin(axis=2)  # argmin: the lowest index of equals
    offset = np.take_along_axis(diff, nearest[..., None, None], axis=2)[:, :, 0]
    some = np.asarray(mask.any(axis=2))
    return np.where(some[..., None], offset, 0.0)
