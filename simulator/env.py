"""The swarm world for learning agents (``pip install -e .[env]``): a PettingZoo parallel
environment, one agent per vehicle, and a Gymnasium environment for one policy shared by
the whole swarm. Both fly simulate's trial through :class:`simulator.episode.Episode`,
which says what an observation, an action and a reward are.

>>> from simulator.env import SwarmParallelEnv
>>> env = SwarmParallelEnv("baseline", SimConfig(vehicles=4, time=1.0))
>>> observations, infos = env.reset(seed=3)
>>> sorted(observations)[:2], observations["uav_0"].shape
(['uav_0', 'uav_1'], (36,))
"""

from __future__ import annotations

import io
from collections.abc import Iterable, Mapping
from pathlib import PurePath

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from simulator.config import SimConfig
from simulator.episode import Episode, Step, described, real_array
from simulator.errors import SimulationError
from simulator.maps import WorldMap, load_map
from simulator.render import Trace, render_png

RENDER_MODES = ("rgb_array",)
METADATA = {"render_modes": list(RENDER_MODES), "render_fps": 20}


class SwarmParallelEnv(ParallelEnv):
    """One agent per vehicle (``uav_0`` … ``uav_{n−1}``): each observes its own sensor
    terminals, a Box of 3·k numbers, and acts with its desired velocity, a Box of 3 within
    ±max_speed (its role's), which ζ constrains. An agent is terminated when its vehicle
    crashes, and every agent still flying is truncated at T. The last step's infos carry
    simulate's record of the trial (``"trial"``)."""

    metadata = {"name": "swarm_gp_v0", **METADATA}

    def __init__(
        self,
        world: str | WorldMap = "baseline",
        config: SimConfig | None = None,
        terminals: tuple[str, ...] | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.core = _Core(world, config, terminals, render_mode)
        self.render_mode = render_mode
        self.possible_agents = [f"uav_{i}" for i in range(self.core.episode.vehicles)]
        self.agents: list[str] = []
        self._index = {agent: i for i, agent in enumerate(self.possible_agents)}
        self._observation = _observations((3 * len(self.core.episode.terminals),))
        bounds = self.core.velocity_bounds()
        self._actions = {
            agent: spaces.Box(-bounds[i], bounds[i], dtype=np.float64)
            for i, agent in enumerate(self.possible_agents)
        }

    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation

    def action_space(self, agent: str) -> spaces.Box:
        return self._actions[agent]

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        observation = self.core.reset(seed)
        self.agents = list(self.possible_agents)
        return {a: observation[i] for i, a in enumerate(self.agents)}, {a: {} for a in self.agents}

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        if not isinstance(actions, Mapping):  # SwarmEnv's (n, 3) array, say
            raise SimulationError(
                "actions: expected a dict of each agent's desired velocity "
                f"({{'uav_0': [x, y, z], …}}), got {described(actions)}"
            )
        acting = self.agents
        rows = np.fromiter((self._index[a] for a in acting), np.int64, len(acting))
        step = self.core.step(self._desired(actions))
        observations = dict(zip(acting, step.observation[rows], strict=True))
        rewards = dict(zip(acting, step.reward[rows].tolist(), strict=True))
        terminations = dict(zip(acting, step.crashed[rows].tolist(), strict=True))
        flying = step.alive[rows]
        truncations = dict(zip(acting, (flying & step.truncated).tolist(), strict=True))
        over = step.truncated or not flying.any()
        info = {"trial": self.core.episode.record().to_dict()} if over else {}
        infos = {a: info for a in acting}
        self.agents = [] if over else [a for a, f in zip(acting, flying, strict=True) if f]
        return observations, rewards, terminations, truncations, infos

    def _desired(self, actions: dict[str, np.ndarray]) -> np.ndarray:
        """The (n, 3) desired velocities; an agent without an action keeps its velocity
        (docs/model.md §5 step 2: a zero v1)."""
        stray = [a for a in actions if a not in self.agents]
        if stray:
            raise SimulationError(
                f"actions: expected agents still flying ({len(self.agents)} of them), "
                f"got {', '.join(map(str, stray[:3]))}{' …' if len(stray) > 3 else ''}"
            )
        desired = np.zeros((self.core.episode.vehicles, 3))
        if actions:
            given = real_array(list(actions.values()))
            if given is None or given.shape != (len(actions), 3):
                raise SimulationError(
                    "actions: expected a desired velocity of 3 real numbers for each agent, "
                    f"got {_what_came(actions.values())}"
                )
            desired[[self._index[a] for a in actions]] = given
        return desired

    def render(self) -> np.ndarray | None:
        return self.core.render()

    def close(self) -> None:
        pass


def _what_came(actions: Iterable[np.ndarray]) -> str:
    """The agents' actions that are not arrays of real numbers, else their shapes."""
    wrong = sorted({described(a) for a in actions if real_array(a) is None})
    if wrong:
        return ", ".join(wrong)
    return f"shapes {', '.join(map(str, sorted({np.shape(a) for a in actions})))}"


class SwarmEnv(gymnasium.Env):
    """The whole swarm under one policy: the observation is every vehicle's, an (n, 3·k)
    array (a crashed vehicle's row as it last was), the action every vehicle's desired
    velocity, (n, 3) within ±max_speed; the reward is the sum of the vehicles'
    (simulator.episode). The episode terminates when every vehicle has crashed and is
    truncated at T; the last step's info carries simulate's record (``"trial"``)."""

    metadata = METADATA

    def __init__(
        self,
        world: str | WorldMap = "baseline",
        config: SimConfig | None = None,
        terminals: tuple[str, ...] | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.core = _Core(world, config, terminals, render_mode)
        self.render_mode = render_mode
        n, size = self.core.episode.vehicles, 3 * len(self.core.episode.terminals)
        self.observation_space = _observations((n, size))
        bounds = self.core.velocity_bounds()
        self.action_space = spaces.Box(-bounds, bounds, dtype=np.float64)

    def reset(
        self, *, seed: int | None = None, options: dict | None = None
    ) -> tuple[np.ndarray, dict]:
        observation = self.core.reset(seed)  # the seed checked as the parallel one's
        super().reset(seed=None if seed is None else self.core.episode.seed)
        return observation, {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        step = self.core.step(action)
        terminated = not step.alive.any()
        over = terminated or step.truncated
        info = {"trial": self.core.episode.record().to_dict()} if over else {}
        return step.observation, float(step.reward.sum()), terminated, step.truncated, info

    def render(self) -> np.ndarray | None:
        return self.core.render()


def _observations(shape: tuple[int, ...]) -> spaces.Box:
    """An observation's Box, unbounded: no bound follows from the model. Positions grow
    with the flight (without limit under the point mass, which no speed limit binds), the
    vectors to targets and obstacles with them, and sensor noise is Gaussian."""
    return spaces.Box(-np.inf, np.inf, shape, np.float64)


class _Core:
    """What both environments share: the episode, an unseeded reset's seed, the pictures."""

    def __init__(
        self,
        world: str | WorldMap,
        config: SimConfig | None,
        terminals: tuple[str, ...] | None,
        render_mode: str | None,
    ) -> None:
        if render_mode not in (None, *RENDER_MODES):
            raise SimulationError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        if not isinstance(world, WorldMap | str | PurePath):
            raise SimulationError(
                f"world: expected a map's name, a map file's path or a WorldMap, got "
                f"{type(world).__name__} {world!r}"
            )
        self.world = world if isinstance(world, WorldMap) else load_map(world)
        config = SimConfig() if config is None else config
        self.episode = Episode(self.world, config, terminals, traced=render_mode is not None)
        self.render_mode = render_mode
        self.trace: Trace | None = None

    def velocity_bounds(self) -> np.ndarray:
        """Each vehicle's action bound per component, (n, 3): its max speed. ζ clamps a
        desired velocity's length to at most max_speed (docs/model.md §5 step 3), so the
        Box holds every velocity ζ gives; a larger action is still taken, and constrained as
        any other."""
        speeds = self.episode.config.vehicle_values("max_speed")
        return np.repeat(speeds[:, None], 3, axis=1)

    def reset(self, seed: int | None) -> np.ndarray:
        if seed is None:  # fresh entropy, as gymnasium does: never the global generator
            seed = int(np.random.SeedSequence().generate_state(1)[0] >> 1)
        observation = self.episode.reset(seed)
        if self.render_mode:
            self.trace = Trace()
            self.trace(0, self.episode.flight.state)
        return observation

    def step(self, desired: np.ndarray) -> Step:
        step = self.episode.step(desired)
        if self.trace is not None:
            self.trace(self.episode.count, self.episode.flight.state)
        return step

    def render(self) -> np.ndarray | None:
        """The flight so far as simulate --render draws it, an (H, W, 3) array."""
        if self.trace is None:
            return None
        from PIL import Image  # matplotlib's own dependency

        record = self.episode.record()
        title = f"{self.world.name}: step {self.episode.count}, seed {record.seed}"
        png = render_png(self.trace.arrays(), self.world, title)
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
