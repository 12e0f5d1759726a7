"""Bad inputs of the learning environments (simulator/env.py, simulator/episode.py): each
refused before anything flies with one SimulationError that says what was expected and
what came, the same in both environments where both take it."""

import math

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
pytest.importorskip("gymnasium")

from simulator.config import SimConfig  # noqa: E402
from simulator.env import SwarmEnv, SwarmParallelEnv  # noqa: E402
from simulator.errors import SimulationError  # noqa: E402

SMALL = SimConfig(vehicles=5, time=3.0)
ENVIRONMENTS = pytest.mark.parametrize(
    "make", [SwarmEnv, SwarmParallelEnv], ids=["gymnasium", "pettingzoo"]
)


@ENVIRONMENTS
@pytest.mark.parametrize(
    ("seed", "message"),
    [
        (-1, "got -1"),
        ("x", "got 'x'"),
        (math.nan, "got nan"),
        ([1, 2], r"got \[1, 2\]"),
        (1.5, "got 1.5"),  # not seed 1
        (True, "got True"),
        (np.int64(-3), "got np.int64.-3."),
    ],
)
def test_a_seed_that_is_not_a_whole_number_from_0_is_refused(make, seed, message):
    env = make("baseline", SMALL)
    with pytest.raises(SimulationError, match=rf"^seed: expected a whole number ≥ 0, {message}$"):
        env.reset(seed=seed)
    assert env.core.episode._flight is None  # nothing started


@ENVIRONMENTS
def test_numpy_s_whole_numbers_are_seeds_as_python_s(make):
    first, _ = make("baseline", SMALL).reset(seed=np.int64(3))
    again, _ = make("baseline", SMALL).reset(seed=3)
    if isinstance(first, dict):
        first, again = first["uav_0"], again["uav_0"]
    assert np.array_equal(first, again)


class Opaque:
    def __repr__(self):
        return "<opaque>"


@pytest.mark.parametrize(
    ("action", "message"),
    [
        ("x", "got str 'x'"),
        (Opaque(), "got Opaque <opaque>"),
        ([[1, 2, 3], [1, 2]], r"got list \[\[1, 2, 3\], \[1, 2\]\]"),  # ragged
        ({"uav_0": [1, 2, 3]}, "got dict"),  # the parallel environment's
        (np.ones((5, 3)) * 1j, r"got an array of complex128, shape \(5, 3\)"),  # not its real part
        (np.full((5, 3), "1"), r"got an array of <U1, shape \(5, 3\)"),  # not read as numbers
    ],
)
def test_an_action_of_the_gymnasium_environment_that_is_not_real_numbers_is_refused(
    action, message
):
    env = SwarmEnv("baseline", SMALL)
    env.reset(seed=0)
    expected = r"^actions: expected an array of real numbers of shape \(5, 3\), "
    with pytest.raises(SimulationError, match=expected + message):
        env.step(action)
    assert env.core.episode.count == 0  # nothing flown


@pytest.mark.parametrize(
    ("actions", "message"),
    [
        (np.zeros((4, 3)), r"^actions: expected a dict of each agent's desired velocity "
         r"\(\{'uav_0': \[x, y, z\], …\}\), got an array of float64, shape \(4, 3\)$"),
        ([np.zeros(3)] * 5, "expected a dict .* got list"),
        (None, "expected a dict .* got NoneType None"),
        ({"uav_0": np.ones(3) * 1j},
         r"3 real numbers for each agent, got an array of complex128, shape \(3,\)$"),
        ({"uav_0": np.ones(3), "uav_1": "fast"}, "for each agent, got str 'fast'$"),
        ({"uav_0": Opaque()}, "for each agent, got Opaque <opaque>$"),
    ],
)  # fmt: skip
def test_actions_of_the_parallel_environment_that_are_not_a_dict_of_real_velocities_are_refused(
    actions, message
):
    env = SwarmParallelEnv("baseline", SMALL)
    env.reset(seed=0)
    with pytest.raises(SimulationError, match=message):
        env.step(actions)
    assert env.core.episode.count == 0


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf, 0.0])
def test_a_non_finite_or_zero_action_keeps_the_velocity_as_in_the_model(value):
    # docs/model.md §5 step 2: "A non-finite or zero v1 means keep the current velocity"
    env = SwarmEnv("baseline", SMALL)
    env.reset(seed=0)
    before = env.core.episode.flight.state.vel[0].copy()
    action = np.ones((5, 3))
    action[2] = value
    env.step(action)
    after = env.core.episode.flight.state.vel[0]
    assert np.array_equal(after[2], before[2]) and not np.array_equal(after[0], before[0])


@ENVIRONMENTS
@pytest.mark.parametrize(
    ("world", "options", "message"),
    [
        ("baseline", {"config": "fast"}, "^config: expected a SimConfig, got str 'fast'$"),
        ("baseline", {"config": 0}, "^config: expected a SimConfig, got int 0$"),  # not the default
        ("baseline", {"config": {"vehicles": 4}}, "got dict {'vehicles': 4}"),
        ("baseline", {"terminals": ("getNearestUnseen",)},
         r"^terminals: getNearestUnseen, which the targets mission of map baseline cannot give "
         r"\(it has targets, no cells to see\): expected those it gives \(terminals=None: all "
         r"of them\)$"),
        ("recon-square", {"terminals": ("myCurPosition", "getTargetPosition")},
         "getTargetPosition, which the recon mission of map recon-square cannot give"),
        ("baseline", {"terminals": ("getClosestOtherRole",)},
         r"^terminals: getClosestOtherRole, which only a swarm of roles gives: expected roles "
         r"\(e.g. SimConfig\(roles=\(15, 5\)\)\), got none$"),
        ("baseline", {"terminals": "myCurPosition"}, "table .*, got str 'myCurPosition'$"),
        ("baseline", {"terminals": 5}, "table .*, got int 5$"),
        ("baseline", {"terminals": (["myCurPosition"],)}, r"got \[\['myCurPosition'\]\]$"),
        ("baseline", {"terminals": ("unitVector", "unitVector")}, "got .'unitVector', 'unit"),
        ("baseline", {"render_mode": "human"}, "^render_mode: expected None or 'rgb_array'"),
        (None, {}, "^world: expected a map's name, a map file's path or a WorldMap, got "
                   "NoneType None$"),
        (123, {}, "got int 123$"),
    ],
)  # fmt: skip
def test_an_environment_of_bad_parts_is_refused(make, world, options, message):
    with pytest.raises(SimulationError, match=message):
        make(world, **({"config": SMALL} | options))


@pytest.mark.parametrize(
    ("world", "given", "not_given"),
    [("baseline", "getTargetPosition", "getNearestUnseen"),
     ("recon-square", "getNearestUnseen", "getTargetPosition")],
)  # fmt: skip
def test_by_default_every_terminal_the_mission_gives_is_observed(world, given, not_given):
    terminals = SwarmEnv(world, SMALL).core.episode.terminals
    assert len(terminals) == 12 and given in terminals and not_given not in terminals


@ENVIRONMENTS
@pytest.mark.parametrize(
    ("world", "config", "terminal"),
    [("recon-square", SMALL, "getNearestUnseen"),
     ("baseline", SMALL.replace(roles=(3, 2)), "getClosestOtherRole")],
)  # fmt: skip
def test_a_terminal_the_mission_or_the_roles_give_is_observed(make, world, config, terminal):
    observation, _ = make(world, config, (terminal,)).reset(seed=0)
    rows = np.stack(list(observation.values())) if isinstance(observation, dict) else observation
    assert rows.shape == (5, 3) and np.abs(rows).sum() > 0  # not the zeros of one ungiven


BURIED = (  # a target 7 inside the ground: only a crash reaches it (simulate refuses it)
    "time = 10\nstart = [0, 0, 0]\ntargets = [[0, -10, 0]]\n"
    "ground = { min = [-100, -20, -100], max = [100, -3, 100] }\n"
)


@ENVIRONMENTS
@pytest.mark.parametrize(
    ("world", "config", "render_mode", "message"),
    [
        ("baseline", SimConfig(vehicles=10**7), None,
         r"^1 trial\(s\) of 10000000 vehicles over 3,200 steps may need 727.6 TiB, more than "
         r"the .* of memory available: expected fewer vehicles$"),
        ("baseline", SimConfig(vehicles=1000, time=1e5), "rgb_array",
         "1000 vehicles over 2,000,000 steps with pictures or a trace may need"),
        ("baseline", SimConfig(time=0.01), None,
         "^time 0.01 at dt 0.05 is 0 steps: expected a simulation of 1 to 10,000,000 steps$"),
        ("baseline", SimConfig(time=1e300), None, "is 2e.301 steps: expected a simulation of 1"),
        ("baseline", SimConfig(contact_substeps=10**9), None, "contact tests each: expected at"),
        ("BURIED", SMALL, None, r"target 1 at \[0.0, -10.0, 0.0\] lies 7 inside the ground"),
    ],
)  # fmt: skip
def test_a_flight_simulate_refuses_is_refused_before_anything_is_allocated(
    make, world, config, render_mode, message, tmp_path, monkeypatch
):
    (tmp_path / "BURIED").write_text(BURIED)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SimulationError, match=message):
        make(world, config, render_mode=render_mode)
