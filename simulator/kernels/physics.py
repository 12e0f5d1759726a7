"""Compiled docs/model.md §5's point mass (``dynamics = "point-mass"``), for a whole batch.

ζ gives the velocity the kinematic model would fly, v; the autopilot asks for the
acceleration that reaches it over the step, a = (v − v0)/dt, and commands the thrust that
gives it once gravity and the drag it predicts from the wind at the step's start are
cancelled: T = m·a + m·g·ŷ − drag(v0 − wind), clipped to ‖T‖ ≤ max_thrust. The thrust and the
wind (the one at the step's start: a gust changes over seconds, a step lasts 0.05 s) are
held over the step, which is integrated in ``substeps`` semi-implicit Euler steps
(pybullet's scheme: v += h·F/m, then p += h·v), the drag changing as the vehicle goes:

    F = T + drag(v − wind) − m·g·ŷ,  drag(u) = −(k1 + k2·‖u‖)·u.

The wind is a constant vector plus, with gust_sigma > 0, a gust of each vehicle: per
component, σ/√J · Σ_j (A_j cos ω_j t + B_j sin ω_j t), a smooth stationary Gaussian process of
standard deviation σ whose amplitudes A_j, B_j ~ N(0, 1) come from the trial's own noise
stream (kernels/noise.py, channels GUST and GUST + 1), drawn once at the start
(``Physics.gusts``, inputs.with_noise_keys).
reference/physics.py is the same in numpy.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from simulator.inputs import GUST_TERMS, Inputs, Physics
from simulator.kernels.noise import normal
from simulator.kernels.types import Array

GUST = 13  # the noise channels of the gusts' amplitudes: 13 (cosines) and 14 (sines)


def with_gusts(inputs: Inputs, n: int) -> Inputs:
    """``inputs`` with every row's gust amplitudes, from the trials' noise keys (``n``
    vehicles a trial); as they are without gusts."""
    physics = inputs.physics
    if not (physics.point_mass and physics.gust_sigma > 0):
        return inputs
    gusts = gust_amplitudes(inputs.noise.keys, n, GUST_TERMS)
    return inputs._replace(physics=physics._replace(gusts=gusts))


@njit(cache=True)
def gust_amplitudes(keys: Array, n: int, terms: int) -> Array:
    """(K·n, 2, terms, 3): row m's cosine (0) and sine (1) amplitudes, from trial m // n's
    key, vehicle m % n."""
    out = np.empty((keys.shape[0] * n, 2, terms, 3))
    for m in range(out.shape[0]):
        for a in range(2):
            for j in range(terms):
                for c in range(3):
                    out[m, a, j, c] = normal(keys[m // n], j, m % n, GUST + a, c)
    return out


@njit(cache=True, inline="always")
def winds(live: Array, physics: Physics, t: float) -> Array:
    """The wind each live row feels at t (rows, 3): the constant wind plus its gust."""
    out = np.empty((live.shape[0], 3))
    gusty, gusts, omega = physics.gust_sigma > 0, physics.gusts, physics.gust_omega
    scale = physics.gust_sigma / math.sqrt(omega.shape[0])
    cos, sin = np.empty(omega.shape[0]), np.empty(omega.shape[0])
    for j in range(omega.shape[0]):
        cos[j], sin[j] = scale * math.cos(omega[j] * t), scale * math.sin(omega[j] * t)
    for m in range(live.shape[0]):
        for c in range(3):
            w = physics.wind[c]
            if gusty and live[m]:
                for j in range(omega.shape[0]):
                    w += gusts[m, 0, j, c] * cos[j] + gusts[m, 1, j, c] * sin[j]
            out[m, c] = w
    return out


@njit(cache=True, inline="always")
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
    """Rows where ``live``: from pos and vel at t0, the step toward the velocity ``wanted``
    (rows, 3); their position and velocity at t0 + dt go to out_pos and out_vel (which may
    be ``wanted`` itself); returns the thrust each row flew (rows, 3). The wind is the one
    at t0, held over the step as the thrust is (a gust changes over seconds, a step lasts
    0.05 s)."""
    wind = winds(live, physics, t0)
    thrust = autopilot(vel, wanted, live, physics, wind, dt)
    integrate(pos, vel, thrust, live, physics, wind, dt, out_pos, out_vel)
    return thrust


@njit(cache=True, inline="always")
def autopilot(
    vel: Array, wanted: Array, live: Array, physics: Physics, wind: Array, dt: float
) -> Array:
    """Each live row's thrust (rows, 3) for the acceleration (wanted − vel)/dt, gravity and
    the drag in ``wind`` (rows, 3) cancelled, clipped to max_thrust; zero for the others."""
    mass, weight, limit = physics.mass, physics.mass * physics.gravity, physics.max_thrust
    k1, k2 = physics.drag_linear, physics.drag_quadratic
    thrust = np.zeros(vel.shape)
    for m in range(vel.shape[0]):
        if not live[m]:
            continue
        ux, uy, uz = vel[m, 0] - wind[m, 0], vel[m, 1] - wind[m, 1], vel[m, 2] - wind[m, 2]
        k = k1 + k2 * math.sqrt(ux * ux + uy * uy + uz * uz)  # drag = −k·u: cancelled
        tx = mass * (wanted[m, 0] - vel[m, 0]) / dt + k * ux
        ty = mass * (wanted[m, 1] - vel[m, 1]) / dt + k * uy + weight
        tz = mass * (wanted[m, 2] - vel[m, 2]) / dt + k * uz
        size = math.sqrt(tx * tx + ty * ty + tz * tz)
        f = limit / size if size > limit else 1.0
        thrust[m, 0], thrust[m, 1], thrust[m, 2] = tx * f, ty * f, tz * f
    return thrust


@njit(cache=True, inline="always")
def integrate(
    pos: Array,
    vel: Array,
    thrust: Array,
    live: Array,
    physics: Physics,
    wind: Array,
    dt: float,
    out_pos: Array,
    out_vel: Array,
) -> None:
    """Live rows over dt under ``thrust`` and ``wind`` (each (rows, 3), held), gravity and
    drag, in physics.substeps semi-implicit Euler steps; other rows left as they are."""
    mass, weight = physics.mass, physics.mass * physics.gravity
    k1, k2 = physics.drag_linear, physics.drag_quadratic
    h = dt / physics.substeps
    for m in range(pos.shape[0]):
        if not live[m]:
            continue
        px, py, pz = pos[m, 0], pos[m, 1], pos[m, 2]
        vx, vy, vz = vel[m, 0], vel[m, 1], vel[m, 2]
        for _ in range(physics.substeps):
            ux, uy, uz = vx - wind[m, 0], vy - wind[m, 1], vz - wind[m, 2]
            k = k1 + k2 * math.sqrt(ux * ux + uy * uy + uz * uz)
            vx += h * (thrust[m, 0] - k * ux) / mass
            vy += h * (thrust[m, 1] - k * uy - weight) / mass
            vz += h * (thrust[m, 2] - k * uz) / mass
            px, py, pz = px + h * vx, py + h * vy, pz + h * vz
        out_pos[m, 0], out_pos[m, 1], out_pos[m, 2] = px, py, pz
        out_vel[m, 0], out_vel[m, 1], out_vel[m, 2] = vx, vy, vz
