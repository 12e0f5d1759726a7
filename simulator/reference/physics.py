"""docs/model.md §5's point mass of reference, in numpy (kernels/physics.py's oracle): the
same wind, autopilot, forces and semi-implicit Euler steps, row arrays at a time. The
gusts' amplitudes are an input (Physics.gusts), drawn from the trial's noise stream as the
kernels draw them."""

from __future__ import annotations

import numpy as np

from simulator.inputs import Physics
from simulator.kernels.types import Array

_UP = np.array([0.0, 1.0, 0.0])


def winds(rows: np.ndarray, physics: Physics, t: float) -> np.ndarray:
    """The wind each of ``rows`` (indices) feels at t, (len(rows), 3)."""
    out = np.broadcast_to(physics.wind, (len(rows), 3)).copy()
    if physics.gust_sigma > 0:
        scale = physics.gust_sigma / np.sqrt(len(physics.gust_omega))
        cos = scale * np.cos(physics.gust_omega * t)
        sin = scale * np.sin(physics.gust_omega * t)
        gusts = physics.gusts[rows]  # (rows, 2, J, 3)
        out += np.einsum("rjc,j->rc", gusts[:, 0], cos) + np.einsum("rjc,j->rc", gusts[:, 1], sin)
    return out


def drag(physics: Physics, air: np.ndarray) -> np.ndarray:
    """The drag force on each row of air-relative velocities ``air`` (rows, 3)."""
    speed = np.linalg.norm(air, axis=1, keepdims=True)
    return -(physics.drag_linear + physics.drag_quadratic * speed) * air


def fly_point_masses(
    pos: Array,
    vel: Array,
    wanted: Array,
    live: Array,
    physics: Physics,
    dt: float,
    t0: float,
    out_pos: Array,
    out_vel: Array,
) -> Array:
    """As the kernel's: the step of the live rows, and the thrust each flew (rows, 3)."""
    rows = np.flatnonzero(live)
    p, v, wind = pos[rows].copy(), vel[rows].copy(), winds(rows, physics, t0)
    weight = physics.mass * physics.gravity * _UP
    thrust = physics.mass * (wanted[rows] - v) / dt - drag(physics, v - wind) + weight
    size = np.linalg.norm(thrust, axis=1, keepdims=True)
    thrust *= np.minimum(1.0, physics.max_thrust / np.maximum(size, 1e-300))
    h = dt / physics.substeps
    for _ in range(physics.substeps):
        v = v + h * (thrust + drag(physics, v - wind) - weight) / physics.mass
        p = p + h * v
    out_pos[rows], out_vel[rows] = p, v
    flown = np.zeros(pos.shape)
    flown[rows] = thrust
    return flown
