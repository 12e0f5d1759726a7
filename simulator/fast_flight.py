"""trial.Flight with the compiled kernels of fast_sense and fast_step (dense swarms)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from simulator import fast_sense, fast_step
from simulator.fitness import BREVE_STEP
from simulator.geometry import closest_static
from simulator.sensors import Senses

_ROW = {name: row for row, name in enumerate(fast_sense.SENSE_ROWS)}


class FastFlight:
    """Per step: one kernel call senses, the controller runs, one kernel call flies."""

    def __init__(self, controller, world, config, state, rngs, tally) -> None:
        self.controller, self.state, self.rngs, self.tally = controller, state, rngs, tally
        self.rows = state.alive.size
        self.senses = Senses(controller.terminals, world, config, self.rows)
        self.kernel_senses = [n for n in controller.terminals if n in _ROW]
        self.wants = np.array([name in self.kernel_senses for name in fast_sense.SENSE_ROWS])
        self.radii = np.array(
            [config.sensor_radius, config.r_crowded, config.r_isolated, config.d_min]
            + [config.d_comfort]
        )
        self.world = (
            world.targets,
            world.box_min,
            world.box_max,
            world.sphere_center.reshape(-1, 3),
            world.sphere_radius.astype(float),
        )
        rho = config.contact_radius
        reach = 2 * rho + 2 * config.max_speed * config.dt
        self.params = np.array(
            [config.dt, config.max_accel, config.max_turn, config.min_speed, config.max_speed]
            + [rho, reach, config.target_radius, config.dt / BREVE_STEP]
        )
        self.static_dist = closest_static(state.pos.reshape(-1, 3), world)[1]

    def advance(self, time: float) -> None:
        st, tally = self.state, self.tally
        desired = self.controller(self._namespace(), self.rows)
        fast_step.fly_step(
            (st.pos, st.vel, st.alive, st.reached),
            np.ascontiguousarray(desired),
            self.static_dist,
            self.world,
            self.params,
            time,
            (tally.center, tally.target, tally.crash_time),
        )

    def _namespace(self) -> SimpleNamespace:
        st = self.state
        values = {}
        if self.kernel_senses:
            table = np.zeros((len(fast_sense.SENSE_ROWS), *st.pos.shape))
            fast_sense.sense_all(
                st.pos, st.vel, st.alive, st.reached, self.world[0], self.radii, self.wants,
                self.world[1:], table,
            )  # fmt: skip
            flat = table.reshape(len(fast_sense.SENSE_ROWS), -1, 3)
            values = {name: flat[_ROW[name]] for name in self.kernel_senses}
        for name in self.senses.names:
            if name not in values:
                values[name] = self.senses.value(name, st, None, self.rngs)
        return SimpleNamespace(**values)
