"""The batch loop: K trials flown together, one controller call per step for all of them.

Every trial keeps its own generator (default_rng(seed + k)) and its own slice of every
array, so a trial's result is the same inside a batch as alone (test_determinism.py). Each
step is three calls of the engine (simulator.kernels): pairs, senses, flight.
"""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType, SimpleNamespace

import numpy as np

from primitives import ROLE_TERMINALS, TEAM_TERMINALS, ungiven_terminals
from simulator import kernels
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.fitness import TrialResult, new_tally, results
from simulator.inputs import Inputs, State, Tally, build_inputs, flight_end, with_noise_keys
from simulator.kernels.physics import with_gusts
from simulator.loading import LoadedController
from simulator.maps import WorldMap
from simulator.program import Program, program_of
from simulator.senses import Senses
from simulator.swarm import start_state
from simulator.teams import check_teams

StepWatcher = Callable[[int, State], None]


def run_trials(
    controller: LoadedController,
    world: WorldMap,
    config: SimConfig,
    seed: int,
    trials: int,
    watcher: StepWatcher | None = None,
) -> list[TrialResult]:
    """Trials seed, seed + 1, …, seed + trials − 1 on ``world``; ``watcher(step, state)``
    sees the state before the first step and after every step."""
    check_controller(controller, config, world)
    seeds = [seed + k for k in range(trials)]
    rngs = [np.random.default_rng(s) for s in seeds]
    inputs = build_inputs(config, world)
    state = start_state(rngs, inputs, config)
    inputs = seeded_inputs(inputs, rngs, config.vehicles)
    end, steps = flight_steps(config, world)
    tally = new_tally(state.alive.shape, inputs.scoring, steps)
    program = program_of(controller.module, controller.name)
    if program is not None and watcher is None:
        _fly_compiled(controller, program, inputs, state, tally, config, steps)
    else:
        _fly_stepwise(controller, inputs, state, rngs, tally, config, steps, watcher)
    return results(tally, state, seeds, world, config, end)


def flown_compiled(controller: LoadedController, watched: bool) -> bool:
    """Whether run_trials flies ``controller`` in compiled code, whole (its PROGRAM, no
    watcher), rather than step by step."""
    return not watched and program_of(controller.module, controller.name) is not None


def check_mission_terminals(controller: LoadedController, world: WorldMap) -> None:
    """A SimulationError where the controller senses what the map's mission cannot give:
    the nearest unseen cell without a recon region, a target on a recon mission."""
    ungiven = mission_cannot_give(controller.terminals, world)
    if ungiven:
        instead = (
            "a recon controller (handcoded-recon, handcoded-unit-recon, or a program of "
            "primitive_set recon)"
            if world.mission.kind == "recon"
            else "a controller of targets (handcoded, handcoded-unit, or a program of "
            "primitive_set T0)"
        )
        raise SimulationError(f"controller {controller.name}: senses {ungiven}: expected {instead}")


def mission_cannot_give(terminals: tuple[str, ...], world: WorldMap) -> str | None:
    """The first of ``terminals`` the map's mission cannot give, with why (for a message:
    simulate's of a controller, the environments' of their terminals), or None."""
    kind = world.mission.kind
    for name in terminals:
        if name in ungiven_terminals(kind):
            has = "cells to see, no targets" if kind == "recon" else "targets, no cells to see"
            if name in TEAM_TERMINALS:
                has = "one team, no enemy"
            return (
                f"{name}, which the {kind} mission of map {world.name} cannot give (it has {has})"
            )
    return None


def roles_needed(terminals: tuple[str, ...], config: SimConfig) -> str | None:
    """The first of ``terminals`` only a swarm of roles gives, where ``config`` has none,
    with why (for a message), or None."""
    role_only = [t for t in terminals if t in ROLE_TERMINALS]
    if not role_only or config.roles:
        return None
    return f"{role_only[0]}, which only a swarm of roles gives"


def check_controller(controller: LoadedController, config: SimConfig, world: WorldMap) -> None:
    """A SimulationError where it senses what the mission cannot give (above), or unless
    the swarm has as many roles as the controller programs (a controller of one program
    flies every role: the roles may still differ by kind), and roles at all where it senses
    what only a swarm of roles gives; on a guard map, its teams (simulator.teams)."""
    check_teams(config, world)
    check_mission_terminals(controller, world)
    role_only = roles_needed(controller.terminals, config)
    if role_only:
        raise SimulationError(
            f"controller {controller.name}: senses {role_only}: expected roles (e.g. "
            "--set roles=15,5), got none"
        )
    if controller.roles == config.role_count or controller.roles == 1:
        return
    if config.roles:
        got = f"roles = {', '.join(map(str, config.roles))} ({len(config.roles)} roles)"
    else:
        got = "no roles (set roles, e.g. --set roles=15,5: the vehicles of each role)"
    raise SimulationError(
        f"controller {controller.name}: expected a swarm of {controller.roles} role"
        f"{'s' if controller.roles != 1 else ''} (one per program), got {got}"
    )


def row_roles(config: SimConfig, trials: int, programs: int) -> np.ndarray:
    """Each row's program (rows: trial by trial, vehicle by vehicle): its role's, or the
    one program of a controller of one (whatever the roles)."""
    if programs == 1:
        return np.zeros(trials * config.vehicles, np.int64)
    return np.tile(config.vehicle_roles(), trials)


def seeded_inputs(inputs: Inputs, rngs: list[np.random.Generator], n: int) -> Inputs:
    """``inputs`` with what each trial draws once its start is drawn: its noise key, and
    the gusts of its ``n`` vehicles."""
    return with_gusts(with_noise_keys(inputs, rngs), n)


def flight_steps(config: SimConfig, world: WorldMap) -> tuple[float, int]:
    """The flight's end time (the configuration's, else the map's) and its control steps;
    a SimulationError where the time is not a whole number of steps (the flight would end
    at another time than the one its results are reported for).

    >>> from simulator.maps import load_map
    >>> flight_steps(SimConfig(time=5.0000001), load_map("baseline"))  # within 2e-6 of 100
    (5.0000001, 100)
    """
    end = flight_end(config, world)
    steps = round(end / config.dt)
    # to within a ten-thousandth of a step (0 steps: simulate refuses the flight itself)
    if steps >= 1 and abs(end / config.dt - steps) > 1e-4:
        raise SimulationError(
            f"time {end:g} at dt {config.dt:g}: expected a whole number of control steps, "
            f"got {end / config.dt:.6g}"
        )
    return end, steps


def _fly_compiled(
    controller: LoadedController,
    program: Program,
    inputs: Inputs,
    state: State,
    tally: Tally,
    config: SimConfig,
    steps: int,
) -> None:
    """The whole batch in compiled code: the controller's PROGRAM on the register machine."""
    wants = Senses(controller.terminals, state.alive.size).wants
    static_dist = kernels.static_distances(state.pos.reshape(-1, 3), inputs.solids)
    roles = row_roles(config, state.alive.shape[0], controller.roles)
    grid = config.uses_grid
    kernels.fly_program(state, inputs, grid, wants, program, roles, steps, static_dist, tally)


def _fly_stepwise(
    controller: LoadedController,
    inputs: Inputs,
    state: State,
    rngs: list[np.random.Generator],
    tally: Tally,
    config: SimConfig,
    steps: int,
    watcher: StepWatcher | None,
) -> None:
    """Step by step from Python, control(s) called each step (watched flights, and modules
    without a PROGRAM)."""
    roles = row_roles(config, len(rngs), controller.roles)
    flight = Flight(controller, inputs, state, rngs, tally, config.uses_grid, row_role=roles)
    if watcher:
        watcher(0, state)
    with np.errstate(all="ignore"):  # a controller's NaN or overflow is its own (§5 step 2)
        for step in range(steps):
            if not state.alive.any():
                break
            flight.advance((step + 1) * config.dt)
            if watcher:
                watcher(step + 1, state)


class Flight:
    """docs/model.md §5 for the whole batch, one step at a time; ``engine`` is simulator.kernels, or
    simulator.reference in the tests that hold the kernels to it. A step is :meth:`sense`
    (what the controller sees) then :meth:`fly` (its desired velocities): :meth:`advance`
    asks ``controller``, an environment (simulator.episode) its policy. ``terminals``: the
    senses to give, by default the controller's; ``row_role``: each row's role, for a
    controller of several."""

    def __init__(
        self,
        controller: LoadedController | None,
        inputs: Inputs,
        state: State,
        rngs: list[np.random.Generator],
        tally: Tally,
        grid: bool = False,
        engine: ModuleType = kernels,
        terminals: tuple[str, ...] | None = None,
        row_role: np.ndarray | None = None,
    ) -> None:
        self.controller, self.inputs, self.state = controller, inputs, state
        self.rngs, self.tally, self.grid = rngs, tally, grid
        self.rows = state.alive.size
        self.row_role = row_role  # each row's role, for a controller of roles
        if terminals is None:
            assert controller is not None, (
                "a Flight senses its controller's terminals, or those given"
            )
            terminals = controller.terminals
        self.senses = Senses(terminals, self.rows)
        self.static_dist = engine.static_distances(state.pos.reshape(-1, 3), inputs.solids)
        table = self.senses.table()
        self.sense_step = engine.bind(
            engine.sense_step, state, inputs, grid, self.senses.wants, table
        )
        self.pairs = engine.sense_step(state, inputs, grid, self.senses.wants, table)
        example = np.zeros((self.rows, 3))
        self.fly_step = engine.bind(
            engine.fly_step, state, example, inputs, *self.pairs, 0.0, self.static_dist, tally
        )

    def advance(self, time: float) -> None:
        """One step ending at ``time``, flown by the controller."""
        assert self.controller is not None, "advance flies a controller; else sense and fly"
        self.fly(self.controller(self.sense(time), self.rows, self.row_role), time)

    def sense(self, time: float) -> SimpleNamespace:
        """What the controller sees at the start of the step ending at ``time``; the pairs
        found on the way are kept for :meth:`fly`."""
        st, inputs = self.state, self.inputs
        table = self.senses.table()
        self.pairs = self.sense_step(st, inputs, self.grid, self.senses.wants, table)
        return self.senses.namespace(
            st, table, self.rngs, inputs.noise, round(time / inputs.motion.dt)
        )

    def fly(self, desired: np.ndarray, time: float) -> None:
        """The step ending at ``time`` with the desired velocities ``desired`` (rows, 3),
        from the state :meth:`sense` saw."""
        desired = np.ascontiguousarray(desired, dtype=np.float64)
        st, inputs = self.state, self.inputs
        self.fly_step(st, desired, inputs, *self.pairs, float(time), self.static_dist, self.tally)
