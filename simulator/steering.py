"""Interactive control of a flight (docs/model.md §4): the user moves a target or appends
one while the swarm flies (the thesis's §6.3: "Priorities may shift and the swarm would
need to be given new goals. Interactive control of the swarm allows this scenario").

``simulate --gui`` flies trial 0 live in pybullet's window (:class:`Sliders`); any other
source of commands (:class:`Script`, the tests') flies the same loop, :func:`fly_steered`.
A moved target becomes a fixed point where it was put (a moving one stops there); an
appended one joins the end of the last sequence (a mission done is then not done until it
is passed). Every command is in the record, the step after whose end it took effect.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from simulator import kernels
from simulator.colours import LEFT_COLOURS
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.fitness import TrialResult, fates_of, new_tally, results
from simulator.inputs import Inputs, State, Targets, build_inputs, build_targets
from simulator.loading import LoadedController
from simulator.maps import WorldMap
from simulator.missions import Mover, Phase
from simulator.swarm import start_state
from simulator.trial import Flight, check_controller, flight_steps, row_roles, seeded_inputs

if TYPE_CHECKING:
    from simulator.scene import PybulletScene  # pybullet: imported only for the window

ACTIONS = ("move", "append")


@dataclass(frozen=True)
class Steer:
    """One command: after step ``step``, target ``target`` moved to ``position``, or a
    target appended there (``target``: its index)."""

    step: int
    action: str  # one of ACTIONS
    target: int
    position: tuple[float, float, float]

    def to_dict(self) -> dict:
        return dataclasses.asdict(self) | {"position": list(self.position)}


class Source(Protocol):
    """Where the commands come from: asked once a step, shown the swarm after it."""

    def commands(self, step: int, state: State, inputs: Inputs) -> list[tuple[str, np.ndarray]]:
        """("move", position) or ("append", position) to apply before step ``step``."""
        ...

    def show(self, state: State, inputs: Inputs, time: float, fates: list[str] | None) -> None:
        """The swarm after the step ending at ``time``; on a guard mission each vehicle's
        fate so far (simulator.fitness.fates_of), else None."""
        ...


class Script:
    """Commands given in advance: {step: [(action, position), ...]} (a source for tests)."""

    def __init__(self, plan: dict[int, list[tuple[str, tuple[float, float, float]]]]) -> None:
        self.plan = plan

    def commands(self, step: int, state: State, inputs: Inputs) -> list[tuple[str, np.ndarray]]:
        return [(action, np.asarray(where, float)) for action, where in self.plan.get(step, [])]

    def show(self, state: State, inputs: Inputs, time: float, fates: list[str] | None) -> None:
        pass


def current_target(state: State, targets: Targets, phase: int) -> int:
    """The target most of trial 0's live vehicles are heading for (the lowest of a tie)."""
    last = int(targets.phase_last[phase])
    aims = np.minimum(state.reached[0][state.alive[0]], last)
    if aims.size == 0:
        return int(targets.phase_first[phase])
    return int(np.bincount(aims).argmax())


def fly_steered(
    controller: LoadedController,
    world: WorldMap,
    config: SimConfig,
    seed: int,
    source: Source,
    watcher: Callable[[int, State], None] | None = None,
) -> tuple[TrialResult, list[Steer], WorldMap]:
    """Trial ``seed`` flown step by step, ``source`` asked for commands before each step;
    its record, the commands as applied, and the map as steered (its targets)."""
    if world.mission.kind == "recon":
        raise SimulationError(
            f"--gui on map {world.name}: a recon mission has no target to move: expected a "
            "map of targets"
        )
    check_controller(controller, config, world)
    rngs = [np.random.default_rng(seed)]
    inputs = build_inputs(config, world)
    state = start_state(rngs, inputs, config)
    inputs = seeded_inputs(inputs, rngs, config.vehicles)
    end, steps = flight_steps(config, world)
    tally = new_tally(state.alive.shape, inputs.scoring, steps)
    flight = Flight(controller, inputs, state, rngs, tally, config.uses_grid,
                    row_role=row_roles(config, 1, controller.roles))  # fmt: skip
    applied: list[Steer] = []
    if watcher:
        watcher(0, state)
    with np.errstate(all="ignore"):
        for step in range(steps):
            if not state.alive.any():
                break
            for action, where in source.commands(step, state, flight.inputs):
                steer, world = _apply(flight, world, action, where, step, config.dt)
                applied.append(steer)
            flight.advance((step + 1) * config.dt)
            fates = fates_of(tally, 0) if tally.fate.shape[1] else None
            source.show(state, flight.inputs, (step + 1) * config.dt, fates)
            if watcher:
                watcher(step + 1, state)
    return results(tally, state, [seed], world, config, end)[0], applied, world


def _apply(
    flight: Flight, world: WorldMap, action: str, where: np.ndarray, step: int, dt: float
) -> tuple[Steer, WorldMap]:
    """The command applied after step ``step``: the map steered, and the flight's targets
    rebuilt from it (inputs.build_targets: one rule for a map's targets and a steered one's)."""
    if action not in ACTIONS or where.shape != (3,) or not np.isfinite(where).all():
        raise SimulationError(f"steering: expected (move or append, a point), got {action!r}")
    inputs, state = flight.inputs, flight.state
    targets = inputs.scoring.targets
    phase = kernels.mission.phase_of(targets, step)
    if action == "move":
        g = current_target(state, targets, phase)
    else:
        g = int(targets.phase_last[-1]) + 1
        flight.tally.done[:] = np.nan  # a new last target: the mission is not done
    steer = Steer(step, action, g, (float(where[0]), float(where[1]), float(where[2])))
    world = _steered_world(world, steer)
    targets = build_targets(world.mission, dt)
    flight.inputs = inputs._replace(scoring=inputs.scoring._replace(targets=targets))
    kernels.mission.aim_all(
        state, kernels.mission.target_points(targets, step * dt), targets.phase_last[phase]
    )
    return steer, world


def _steered_world(world: WorldMap, steer: Steer) -> WorldMap:
    """The map as steered: a moved target a point where it was put, an appended one last."""
    phases = list(world.mission.phases)
    index = steer.target
    for p, phase in enumerate(phases):
        movers = list(phase.targets)
        if steer.action == "move" and index < len(movers):
            movers[index] = Mover("point", steer.position)
            phases[p] = Phase(phase.time, tuple(movers))
            break
        index -= len(movers)
    if steer.action == "append":
        last = phases[-1]
        phases[-1] = Phase(last.time, (*last.targets, Mover("point", steer.position)))
    mission = dataclasses.replace(world.mission, phases=tuple(phases))
    return dataclasses.replace(world, mission=mission, targets=mission.starts())


def window_scene(world: WorldMap, config: SimConfig, gui: bool = True) -> PybulletScene:
    """The live window's scene: the map and a cone per vehicle, coloured by its role (a
    guard mission's team) as the PNG and the GIF colour it; ``gui`` False: the same scene
    without a window (pybullet DIRECT), as the tests build it."""
    from simulator.scene import PybulletScene

    roles = config.vehicle_roles() if config.roles else None
    return PybulletScene(world, config, gui, config.vehicles, roles)


def mark_new_leavers(
    scene: PybulletScene, pos: np.ndarray, fates: list[str] | None, marked: set[int]
) -> set[int]:
    """A mark where each raider that struck or was intercepted since ``marked`` left (its
    last position), coloured as the PNG marks it; the vehicles marked now."""
    if fates is None:
        return marked
    new = {i for i, fate in enumerate(fates) if fate in LEFT_COLOURS and i not in marked}
    for i in sorted(new):
        scene.mark_left(pos[i], fates[i])
    return marked | new


class Sliders:
    """pybullet's window: the swarm drawn each step, three sliders placing the current
    target (x, y, z) and a button appending one at the sliders' point."""

    def __init__(self, world: WorldMap, config: SimConfig, pace: float) -> None:
        import pybullet as p

        self.p, self.pace = p, pace
        self.scene = window_scene(world, config)
        client = self.scene.client
        p.configureDebugVisualizer(p.COV_ENABLE_GUI, 1, physicsClientId=client)
        first = world.targets[0] if len(world.targets) else world.start
        self.sliders = [
            p.addUserDebugParameter(axis, c - 60, c + 60, c, physicsClientId=client)
            for axis, c in zip("xyz", first.tolist(), strict=True)
        ]
        self.button = p.addUserDebugParameter("append a target", 1, 0, 0, physicsClientId=client)
        self.last = np.array(first, float)
        self.pressed = 0.0
        self.marked: set[int] = set()  # the vehicles whose leaving is marked

    def commands(self, step: int, state: State, inputs: Inputs) -> list[tuple[str, np.ndarray]]:
        p, client = self.p, self.scene.client
        where = np.array([p.readUserDebugParameter(s, physicsClientId=client)
                          for s in self.sliders])  # fmt: skip
        pressed = p.readUserDebugParameter(self.button, physicsClientId=client)
        out: list[tuple[str, np.ndarray]] = []
        if pressed != self.pressed:
            self.pressed = pressed
            out.append(("append", where))
        elif not np.allclose(where, self.last):
            out.append(("move", where))
        self.last = where
        return out

    def show(self, state: State, inputs: Inputs, time: float, fates: list[str] | None) -> None:
        import time as clock

        self.scene.place_cones(state.pos[0], state.vel[0], state.alive[0])
        self.marked = mark_new_leavers(self.scene, state.pos[0], fates, self.marked)
        self.scene.place_targets(kernels.mission.target_points(inputs.scoring.targets, time))
        clock.sleep(self.pace)

    def close(self) -> None:
        self.scene.close()
