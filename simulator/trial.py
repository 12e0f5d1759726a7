"""The batch loop: K trials flown together, one controller call per step for all of them.

Every trial keeps its own generator (default_rng(seed + k)) and its own slice of every
array, so a trial's result is the same inside a batch as alone (test_determinism.py).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from simulator import collisions
from simulator.config import SimConfig
from simulator.controllers import Controller
from simulator.dynamics import constrain
from simulator.fitness import Tally, TrialResult
from simulator.geometry import closest_static
from simulator.maps import WorldMap
from simulator.neighbours import neighbours
from simulator.sensors import Senses
from simulator.swarm import SwarmState, start_state

Recorder = Callable[[int, SwarmState], None]


def run_trials(
    controller: Controller,
    world: WorldMap,
    config: SimConfig,
    seed: int,
    trials: int,
    recorder: Recorder | None = None,
) -> list[TrialResult]:
    """Trials seed, seed + 1, …, seed + trials − 1 on ``world``; ``recorder(step, state)``
    sees the state before the first step and after every step."""
    seeds = [seed + k for k in range(trials)]
    rngs = [np.random.default_rng(s) for s in seeds]
    state = start_state(rngs, world, config)
    end = config.time if config.time is not None else world.time
    tally = Tally(state.alive.shape, world, config, end)
    flight = _flight_class(config, state)(controller, world, config, state, rngs, tally)
    if recorder:
        recorder(0, state)
    for step in range(round(end / config.dt)):
        if not state.alive.any():
            break
        flight.advance((step + 1) * config.dt)
        if recorder:
            recorder(step + 1, state)
    return tally.results(state, seeds)


class Flight:
    """One step of SPEC §5 for the whole batch; holds what carries over between steps."""

    def __init__(self, controller, world, config, state, rngs, tally: Tally) -> None:
        self.controller, self.world, self.config = controller, world, config
        self.state, self.rngs, self.tally = state, rngs, tally
        k, n = state.alive.shape
        self.rows = k * n
        self.dense = _dense(config, n)
        self.senses = Senses(controller.terminals, world, config, self.rows)
        self.rho = config.contact_radius
        self.reach = 2 * self.rho + 2 * config.max_speed * config.dt
        self.static_dist = closest_static(state.pos.reshape(-1, 3), world)[1]

    def advance(self, time: float) -> None:
        """One step ending at ``time``, its crashes and objectives tallied."""
        self.tally.crashed(self.step(), time)
        self.tally.add_step(self.state)

    def step(self) -> np.ndarray:
        """Sense, control, constrain, move, collide, reach targets; the newly crashed."""
        st, cfg = self.state, self.config
        nb = None
        if self.dense or self.senses.wants_neighbours:
            nb = neighbours(st.pos, st.alive, cfg.sensor_radius, self.dense)
        desired = self.controller(self.senses.namespace(st, nb, self.rngs), self.rows)
        v0 = st.vel.reshape(-1, 3)
        vel = constrain(v0, desired, cfg).reshape(st.vel.shape)
        new_pos = st.pos + vel * cfg.dt
        crashed = self._collide(nb, new_pos, vel) & st.alive
        st.alive &= ~crashed
        live = st.alive[..., None]
        st.pos = np.where(live, new_pos, st.pos)  # the crashed stay where they were last seen
        st.vel = np.where(live, vel, st.vel)
        self._reach_targets()
        return crashed

    def _collide(self, nb, new_pos, vel) -> np.ndarray:
        st, cfg = self.state, self.config
        hits, self.static_dist = collisions.static_hits(
            st.pos.reshape(-1, 3),
            new_pos.reshape(-1, 3),
            self.static_dist,
            st.alive.reshape(-1),
            self.world,
            self.rho,
        )
        if self.dense:
            vv = collisions.vehicle_hits_dense(nb, vel, cfg.dt, 2 * self.rho, self.reach)
        else:
            vv = collisions.vehicle_hits_tree(
                st.pos, st.alive, vel, cfg.dt, 2 * self.rho, self.reach
            )
        return hits.reshape(vv.shape) | vv

    def _reach_targets(self) -> None:
        st = self.state
        aim = self.world.targets[st.current_target()]
        gap = st.pos - aim
        inside = np.einsum("knc,knc->kn", gap, gap) <= self.config.target_radius**2
        st.reached += inside & st.alive & (st.reached < st.n_targets)


def _flight_class(config: SimConfig, state: SwarmState) -> type:
    """The compiled flight where it applies (dense search, numba present), else numpy's."""
    if config.engine == "numpy" or not _dense(config, state.alive.shape[1]):
        return Flight
    try:
        from simulator.fast_flight import FastFlight
    except ImportError:  # numba missing: the numpy flight computes the same
        return Flight
    return FastFlight


def _dense(config: SimConfig, n: int) -> bool:
    if config.neighbour_search == "auto":
        return n < config.kdtree_from
    return config.neighbour_search == "dense"
