"""One trial flown a step at a time by a policy outside the simulator: the core of the
learning environments (simulator/env.py), with no dependency of theirs.

The trial is simulate's trial 0 of ``--seed SEED`` (the same start, the same generator, the
same kernels, through :class:`simulator.trial.Flight`), so a policy that returns what a
controller module returns flies exactly simulate's trial. Observations are the sensor
terminals of the primitive table (all, or a chosen subset, in the order given), each three
numbers, as a controller sees them; the action is each vehicle's desired velocity, which
ζ constrains as every controller's (docs/model.md §5).

**Rewards** (docs/model.md §7). Each step's rewards sum to minus what the step adds to the
trial's C + D + CP, so that an episode's return, summed over the vehicles, is
−(C + D + CP) of simulate's record (to rounding):

- C and D are the swarm's (each a mean over its vehicles), so what a step adds to them is
  shared equally by the vehicles alive after it: each gets −(ΔC + ΔD) / live (with a
  tracking mission's A, or recon's U in D's place, shared alike);
- a vehicle that crashes in a step gets its own crash penalty, −β·L·(T − t_crash) / 0.05,
  and nothing of C and D from that step on.

F itself is not a sum over steps (its factor (n·|G| − R) / (n·|G| + 1) is known only at the
end): the last step's record (:meth:`Episode.record`) is simulate's, F included.
"""

from __future__ import annotations

import reprlib
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from primitives import TERMINALS, swarm_terminals
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.fitness import TrialResult, new_tally, results
from simulator.inputs import BREVE_STEP, Tally, build_inputs
from simulator.loading import NUMERIC_KINDS
from simulator.maps import WorldMap
from simulator.preflight import check_size, check_targets
from simulator.swarm import start_state
from simulator.trial import (
    Flight,
    flight_steps,
    mission_cannot_give,
    roles_needed,
    seeded_inputs,
)


@dataclass(frozen=True)
class Step:
    """What one step gives: every vehicle's next observation and reward, which vehicles
    crashed in it, and whether the trial is over."""

    observation: np.ndarray  # (n, 3·k)
    reward: np.ndarray  # (n,): zero for a vehicle that had crashed before the step
    crashed: np.ndarray  # (n,) bool: crashed in this step
    alive: np.ndarray  # (n,) bool: flying after it
    truncated: bool  # the trial's time is up (T)


class Episode:
    """simulate's trial, a step at a time: :meth:`reset`, then :meth:`step` until every
    vehicle has crashed or ``truncated``."""

    def __init__(
        self,
        world: WorldMap,
        config: SimConfig,
        terminals: tuple[str, ...] | None = None,
        traced: bool = False,
    ) -> None:
        """``traced``: every step's state is kept (for pictures), which the memory counts."""
        if not isinstance(config, SimConfig):
            raise SimulationError(f"config: expected a SimConfig, got {described(config)}")
        if world.mission.kind == "guard":  # its rewards would be one swarm's C + D + CP
            raise SimulationError(
                f"map {world.name}: expected a mission of one swarm, got a guard mission (its "
                "two teams' fitness is not an environment's rewards yet)"
            )
        self.world, self.config = world, config
        self.terminals = observed_terminals(terminals, world, config)
        check_size(config, world, 1, traced)  # simulate's refusals, before any allocation
        check_targets(world, config)
        self.end, self.steps = flight_steps(config, world)
        self.inputs = build_inputs(config, world)
        self.vehicles = config.vehicles
        self.seed = 0
        self.count = 0  # steps flown
        self._flight: Flight | None = None

    def reset(self, seed: int) -> np.ndarray:
        """The start of simulate's trial of ``--seed seed``; its first observation."""
        self.seed, self.count = checked_seed(seed), 0
        rngs = [np.random.default_rng(self.seed)]
        state = start_state(rngs, self.inputs, self.config)
        inputs = seeded_inputs(self.inputs, rngs, self.vehicles)
        tally = new_tally(state.alive.shape, self.inputs.scoring, self.steps)
        grid = self.config.uses_grid
        self._flight = Flight(None, inputs, state, rngs, tally, grid, terminals=self.terminals)
        return self._observe()

    @property
    def flight(self) -> Flight:
        if self._flight is None:
            raise SimulationError("the episode has not started: call reset first")
        return self._flight

    def step(self, desired: np.ndarray) -> Step:
        """Fly one step with every vehicle's desired velocity (n, 3); rows of crashed
        vehicles are not read."""
        flight = self.flight
        if self.count >= self.steps or not flight.state.alive.any():
            raise SimulationError("the episode is over: call reset to start another")
        given = real_array(desired)
        if given is None:
            raise SimulationError(
                f"actions: expected an array of real numbers of shape ({self.vehicles}, 3), "
                f"got {described(desired)}"
            )
        if given.shape != (self.vehicles, 3):
            raise SimulationError(
                f"actions: expected an array of shape ({self.vehicles}, 3), got {given.shape}"
            )
        tally, state = flight.tally, flight.state
        before, c0, d0 = state.alive[0].copy(), tally.center[0], _goal_term(tally)
        self.count += 1
        with np.errstate(all="ignore"):  # a policy's NaN or overflow is its own (§5 step 2)
            flight.fly(given, self.count * self.config.dt)
        alive = state.alive[0].copy()
        live = int(np.count_nonzero(alive))
        share = -((tally.center[0] - c0) + (_goal_term(tally) - d0)) / live if live else 0.0
        reward = np.where(alive, share, 0.0)
        crashed = before ^ alive  # nobody comes back: the crashed of this step
        if live < np.count_nonzero(before):
            lost = (self.end - tally.crash_time[0, crashed]) / BREVE_STEP
            reward[crashed] = -self.config.beta * self.world.path_length * lost
        return Step(self._observe(), reward, crashed, alive, self.count >= self.steps)

    def record(self) -> TrialResult:
        """simulate's record of the trial as flown so far (its figures once it is over)."""
        flight = self.flight
        return results(flight.tally, flight.state, [self.seed], self.world, self.config, self.end)[
            0
        ]

    def senses_of(self, observation: np.ndarray) -> SimpleNamespace:
        """An observation (n, 3·k) as a controller's ``s``: one (n, 3) array per terminal,
        so that a controller module can be the policy (``control(senses_of(obs), n)``)."""
        return SimpleNamespace(**{
            name: np.ascontiguousarray(observation[:, 3 * i : 3 * i + 3])
            for i, name in enumerate(self.terminals)
        })  # fmt: skip

    def _observe(self) -> np.ndarray:
        s = self.flight.sense((self.count + 1) * self.config.dt)
        return np.concatenate([getattr(s, name) for name in self.terminals], axis=1)


def observed_terminals(
    terminals: tuple[str, ...] | None, world: WorldMap, config: SimConfig
) -> tuple[str, ...]:
    """The terminals observed: those chosen, or every one the mission gives a swarm of one
    role; a SimulationError for any other, as simulate refuses a controller that senses
    what the mission or the swarm cannot give (it would observe zeros)."""
    if terminals is None:
        return swarm_terminals(world.mission.kind)
    names = _table_names(terminals)
    ungiven = mission_cannot_give(names, world)
    if ungiven:
        raise SimulationError(
            f"terminals: {ungiven}: expected those it gives (terminals=None: all of them)"
        )
    role_only = roles_needed(names, config)
    if role_only:
        raise SimulationError(
            f"terminals: {role_only}: expected roles (e.g. SimConfig(roles=(15, 5))), got none"
        )
    return names


def _table_names(terminals: object) -> tuple[str, ...]:
    names = tuple(terminals) if isinstance(terminals, tuple | list) else ()
    if (
        not names
        or not all(isinstance(t, str) and t in TERMINALS for t in names)
        or len(set(names)) < len(names)
    ):
        got = list(names) if isinstance(terminals, tuple | list) else described(terminals)
        raise SimulationError(
            f"terminals: expected distinct names of the primitive table "
            f"({', '.join(TERMINALS)}), got {got}"
        )
    return names


def real_array(value: object) -> np.ndarray | None:
    """``value`` as an array of floats, or None unless it is an array of real numbers:
    numpy would fly a complex number's real part, read text as numbers, and raise its
    own words for a ragged list or an object."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):  # ragged
        return None
    return np.asarray(array, np.float64) if array.dtype.kind in NUMERIC_KINDS else None


def described(value: object) -> str:
    """What came, for a message: an array's dtype and shape, else its type and value."""
    if isinstance(value, np.ndarray):
        return f"an array of {value.dtype}, shape {value.shape}"
    return f"{type(value).__name__} {reprlib.repr(value)}"


def checked_seed(seed: object) -> int:
    """``seed`` as simulate's ``--seed`` takes it, a whole number ≥ 0 (numpy's too), or a
    SimulationError: numpy's generator would refuse a negative one in its own words, and
    int() would fly 1.5 as seed 1."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise SimulationError(f"seed: expected a whole number ≥ 0, got {reprlib.repr(seed)}")
    return int(seed)


def _goal_term(tally: Tally) -> float:
    """D so far, with a mission's term (tracking's A, or recon's U in D's place: D is 0)."""
    return float(tally.target[0] + tally.mission[0])
