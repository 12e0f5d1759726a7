"""The learning environments (simulator/env.py, simulator/episode.py): the ecosystems' own
API checks, and simulate's trial flown exactly by a controller acting as the policy."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402
from pettingzoo.test import parallel_api_test, parallel_seed_test  # noqa: E402

from converter import Node, render_module  # noqa: E402
from primitives import SWARM_TERMINALS  # noqa: E402
from simulator.config import SimConfig  # noqa: E402
from simulator.env import SwarmEnv, SwarmParallelEnv  # noqa: E402
from simulator.errors import SimulationError  # noqa: E402
from simulator.loading import load_controller  # noqa: E402
from simulator.maps import load_map  # noqa: E402
from simulator.trial import run_trials  # noqa: E402
from tests.simulator.conftest import OBSTACLE_WORLD, controller_path  # noqa: E402

SMALL = SimConfig(vehicles=5, time=3.0)


def test_the_parallel_environment_passes_pettingzoo_s_api_test():
    parallel_api_test(SwarmParallelEnv("baseline", SMALL), num_cycles=100)


def test_the_parallel_environment_passes_pettingzoo_s_seed_test():
    parallel_seed_test(lambda: SwarmParallelEnv("map2", SMALL), num_cycles=50)


# the observations are unbounded by design (simulator.env._observations); the actions are
# not, and an infinite action Box (the checker's warning) is an error
@pytest.mark.filterwarnings("ignore:.*A Box observation space m..imum value is:UserWarning")
@pytest.mark.filterwarnings("error:.*A Box action space:UserWarning")
@pytest.mark.parametrize("config", [SMALL, SMALL.replace(roles=(3, 2), role_max_speed=(2, 3))])
def test_the_gymnasium_environment_passes_gymnasium_s_checker(config):
    check_env(SwarmEnv("baseline", config), skip_render_check=True)


@pytest.mark.parametrize(
    ("config", "speeds"),
    [
        (SMALL, [2.0] * 5),
        (SMALL.replace(roles=(3, 2), role_max_speed=(1.5, 3.0)), [1.5] * 3 + [3.0] * 2),
    ],
)
def test_an_action_is_bounded_by_each_vehicle_s_max_speed(config, speeds):
    gym, parallel = SwarmEnv("baseline", config), SwarmParallelEnv("baseline", config)
    high = np.repeat(np.array(speeds)[:, None], 3, axis=1)
    assert np.array_equal(gym.action_space.high, high)
    assert np.array_equal(gym.action_space.low, -high)
    for i, agent in enumerate(parallel.possible_agents):
        box = parallel.action_space(agent)
        assert np.array_equal(box.high, high[i]) and np.array_equal(box.low, -high[i])


def test_an_action_beyond_max_speed_flies_as_its_direction_at_max_speed():
    # ζ (docs/model.md §5 step 3) clamps the length: the Box's bound loses no velocity
    direction, flown = np.array([1.0, 2.0, -3.0]) / np.sqrt(14), []
    for length in (2.0, 50.0, 1e6):
        env = SwarmEnv("baseline", SMALL)
        env.reset(seed=0)
        env.step(np.tile(length * direction, (5, 1)))
        flown.append(env.core.episode.flight.state.vel[0].copy())
    np.testing.assert_allclose(flown[1:], [flown[0], flown[0]], rtol=1e-12)


def seek_and_avoid(tmp_path):
    path = tmp_path / "seek.py"
    seek = Node("normalize", (Node("myClosestNeighbor"),))
    path.write_text(render_module(Node("vSub", (Node("getTargetPosition"), seek))))
    return load_controller(path)


CONTROLLERS = {
    "appendix_d": lambda tmp_path: load_controller(controller_path("appendix_d")),
    "seek_and_avoid": seek_and_avoid,
}
WORLDS = {"baseline": lambda: load_map("baseline"), "map2": lambda: load_map("map2"),
          "obstacles": lambda: OBSTACLE_WORLD}  # fmt: skip


def fly_gym(controller, world, config, seed):
    env = SwarmEnv(world, config)
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        action = controller(env.core.episode.senses_of(obs), config.vehicles)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return info["trial"], total


def fly_parallel(controller, world, config, seed):
    env = SwarmParallelEnv(world, config)
    obs, _ = env.reset(seed=seed)
    total, k = 0.0, 3 * len(SWARM_TERMINALS)
    while env.agents:
        full = np.zeros((config.vehicles, k))  # a crashed vehicle's row: read by nobody
        for agent, row in obs.items():
            full[env.possible_agents.index(agent)] = row
        action = controller(env.core.episode.senses_of(full), config.vehicles)
        acting = {a: action[env.possible_agents.index(a)] for a in env.agents}
        obs, rewards, _, _, infos = env.step(acting)
        total += sum(rewards.values())
    return next(iter(infos.values()))["trial"], total


@pytest.mark.parametrize("fly", [fly_gym, fly_parallel], ids=["gymnasium", "pettingzoo"])
@pytest.mark.parametrize(
    ("controller", "world", "config", "seed"),
    [
        ("appendix_d", "map2", SimConfig(time=20.0), 7),
        ("seek_and_avoid", "baseline", SimConfig(time=15.0, sensor_noise=0.05), 3),
        ("appendix_d", "obstacles", SimConfig(time=10.0, obstacle_sense="surface"), 1),
        ("seek_and_avoid", "baseline", SimConfig(vehicles=8, time=25.0, actuator_noise=0.1), 11),
    ],
)
def test_a_controller_as_the_policy_flies_simulate_s_trial_exactly(
    tmp_path, fly, controller, world, config, seed
):
    ctl, world = CONTROLLERS[controller](tmp_path), WORLDS[world]()
    (expected,) = run_trials(ctl, world, config, seed, 1)
    record, total = fly(ctl, world, config, seed)
    assert record == expected.to_dict()
    assert expected.crashes > 0 or expected.targets_reached > 0  # a flight that tests something
    terms = expected.center_dist + expected.target_dist + expected.crash_penalty
    assert total == pytest.approx(-terms, rel=1e-12)  # the return: −(C + D + CP)


def test_a_reset_with_a_seed_gives_the_same_start_again():
    env = SwarmEnv("baseline", SMALL)
    first, _ = env.reset(seed=5)
    env.step(np.ones((5, 3)))
    again, _ = env.reset(seed=5)
    other, _ = env.reset(seed=6)
    assert np.array_equal(first, again) and not np.array_equal(first, other)


def test_a_chosen_subset_of_terminals_is_observed_in_its_order():
    env = SwarmEnv("baseline", SMALL, terminals=("unitVector", "myCurPosition"))
    obs, _ = env.reset(seed=0)
    assert obs.shape == (5, 6) and env.observation_space.shape == (5, 6)
    assert np.array_equal(obs[:, :3], np.ones((5, 3)))
    assert np.array_equal(obs[:, 3:], env.core.episode.flight.state.pos[0])


def test_the_rgb_array_is_the_flight_so_far():
    env = SwarmParallelEnv("baseline", SMALL, render_mode="rgb_array")
    env.reset(seed=0)
    env.step({a: np.array([1.0, 0, 0]) for a in env.agents})
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    assert frame.std() > 0  # a picture, not a blank
    assert SwarmParallelEnv("baseline", SMALL).render() is None  # no render_mode: nothing


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: SwarmEnv("baseline", SMALL, terminals=("getWeather",)), "terminals: expected"),
        (lambda: SwarmEnv("baseline", SMALL, terminals=()), "terminals: expected"),
        (lambda: SwarmEnv("nowhere", SMALL), "nowhere"),
    ],
)
def test_bad_environments_are_refused(make, message):
    with pytest.raises(SimulationError, match=message):
        make()


def test_bad_steps_are_refused():
    env = SwarmEnv("baseline", SimConfig(vehicles=5, time=0.1))
    with pytest.raises(SimulationError, match="call reset first"):
        env.step(np.ones((5, 3)))
    env.reset(seed=0)
    with pytest.raises(SimulationError, match=r"expected an array of shape \(5, 3\), got \(4, 3\)"):
        env.step(np.ones((4, 3)))
    env.step(np.ones((5, 3)))
    _, _, _, truncated, _ = env.step(np.ones((5, 3)))
    assert truncated
    with pytest.raises(SimulationError, match="the episode is over"):
        env.step(np.ones((5, 3)))
    with pytest.raises(SimulationError, match="render_mode"):
        SwarmEnv("baseline", SMALL, render_mode="human")


@pytest.mark.parametrize(
    ("actions", "message"),
    [
        ({"uav_9": np.ones(3)}, "expected agents still flying .5 of them., got uav_9"),
        ({"uav_0": np.ones(2)}, r"3 real numbers for each agent, got shapes \(2,\)"),
        ({"uav_0": np.ones(3), "uav_1": np.ones(4)}, r"got shapes \(3,\), \(4,\)"),
        ({"uav_0": 2.0}, r"got shapes \(\)"),
    ],
)
def test_bad_actions_of_the_parallel_environment_are_refused(actions, message):
    env = SwarmParallelEnv("baseline", SMALL)
    env.reset(seed=0)
    with pytest.raises(SimulationError, match=message):
        env.step(actions)
    assert env.core.episode.count == 0  # nothing flown


def test_an_agent_without_an_action_keeps_its_velocity():
    env = SwarmParallelEnv("baseline", SMALL)
    env.reset(seed=0)
    before = env.core.episode.flight.state.vel[0].copy()
    env.step({})
    assert np.array_equal(env.core.episode.flight.state.vel[0], before)
