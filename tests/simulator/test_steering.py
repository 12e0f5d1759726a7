"""Interactive control (issue 21): targets moved and appended while the swarm flies, through
the loop simulate --gui flies (simulator.steering), its commands from a script."""

import numpy as np
import pytest

from simulator import SimConfig, load_controller, load_map, run_trials
from simulator.errors import SimulationError
from simulator.render import Trace
from simulator.steering import Script, fly_steered
from tests.simulator.conftest import make_map

CONFIG = SimConfig(vehicles=6, time=20.0)


def flown(plan, world=None, config=CONFIG, seed=3):
    world = world or load_map("baseline")
    trace = Trace()
    result, steers, steered = fly_steered(
        load_controller("handcoded"), world, config, seed, Script(plan), trace
    )
    return result, steers, steered, trace


def test_unsteered_it_is_simulate_s_trial():
    result, steers, steered, _ = flown({})
    assert steers == [] and steered.targets.tolist() == load_map("baseline").targets.tolist()
    assert result == run_trials(load_controller("handcoded"), load_map("baseline"), CONFIG, 3, 1)[0]


def test_a_moved_target_is_where_every_vehicle_heading_for_it_now_heads():
    result, steers, steered, trace = flown({40: [("move", (0.0, 8.0, -4.0))]})
    (steer,) = steers
    assert (steer.step, steer.action, steer.position) == (40, "move", (0.0, 8.0, -4.0))
    heading = trace.reached[41][0] == steer.target  # those heading for it after the step
    assert heading.any()
    assert steered.targets[steer.target].tolist() == [0.0, 8.0, -4.0]
    unsteered = flown({})[0]
    assert result != unsteered and result.target_dist != unsteered.target_dist
    trace.steering = [s.to_dict() for s in steers]  # as simulate --gui records them
    rows = trace.arrays()["steering"]
    assert rows.tolist() == [[40, 0, steer.target, 0.0, 8.0, -4.0]]


def test_an_appended_target_is_the_last_and_is_counted():
    # one target near the start, reached at once; then one appended 6 to the side
    world = make_map([(0.0, 2.0, 0.0)], time=30.0)
    config = SimConfig(vehicles=4, time=30.0, target_radius=4.0)
    before = flown({}, world, config)[0]
    result, steers, steered, _ = flown({100: [("append", (6.0, 2.0, 0.0))]}, world, config)
    assert steers[0].target == 1 and len(steered.targets) == 2
    assert result.targets_reached > before.targets_reached  # someone reached the new one
    assert before.completion_time < 100 * config.dt < result.completion_time  # done again later


def test_a_moving_target_moved_stops_where_it_was_put():
    world = load_map("tracking-circle")
    _, steers, steered, trace = flown({30: [("move", (5.0, 5.0, 5.0))]}, world)
    assert steered.mission.targets[0].shape == "point" and not steered.mission.moving
    assert steers[0].target == 0


@pytest.mark.parametrize(
    ("world", "plan", "message"),
    [
        ("recon-square", {}, "a recon mission has no target to move"),
        ("baseline", {3: [("teleport", (0.0, 0.0, 0.0))]}, "expected (move or append, a point)"),
        ("baseline", {3: [("move", (0.0, np.nan, 0.0))]}, "expected (move or append, a point)"),
    ],
)
def test_bad_steering_is_refused(world, plan, message):
    controller = "handcoded-recon" if world.startswith("recon") else "handcoded"
    with pytest.raises(SimulationError, match=message.replace("(", r"\(").replace(")", r"\)")):
        fly_steered(load_controller(controller), load_map(world), CONFIG, 0, Script(plan))


def test_the_window_s_scene_shows_each_target_where_it_is_and_an_appended_one():
    """The scene half of simulate --gui, in pybullet's DIRECT mode (no display here: the
    window's sliders themselves are not tested)."""
    import pybullet as p

    from simulator.scene import PybulletScene

    world = load_map("baseline")
    scene = PybulletScene(world, SimConfig(), gui=False, vehicles=2)
    try:
        points = np.vstack([world.targets + 1.0, [[1.0, 2.0, 3.0]]])
        scene.place_targets(points)
        where = [p.getBasePositionAndOrientation(t, physicsClientId=scene.client)[0]
                 for t in scene.targets]  # fmt: skip
        assert np.allclose(where, points)
    finally:
        scene.close()


@pytest.mark.parametrize(
    ("map_name", "config", "roles"),
    [
        ("guard", SimConfig(vehicles=5, roles=(3, 2)), [0, 0, 0, 1, 1]),  # raiders, guards
        ("baseline", SimConfig(vehicles=2), [0, 0]),  # one program: one colour
    ],
)
def test_the_window_colours_each_vehicle_by_its_team_as_the_png_does(map_name, config, roles):
    """The live window's scene (simulate --gui), built without its window (pybullet
    DIRECT): each cone the colour the PNG gives its role (simulator.colours)."""
    from matplotlib.colors import to_rgba

    from simulator.colours import ROLE_FLYING, rgba
    from simulator.steering import window_scene

    scene = window_scene(load_map(map_name), config, gui=False)
    try:
        drawn = scene.cone_colours()
    finally:
        scene.close()
    assert all(to_rgba(c) == rgba(c) for c in ROLE_FLYING)  # the PNG's reading of each
    # pybullet keeps a colour as float32s
    assert drawn == [tuple(np.float32(rgba(ROLE_FLYING[k])).tolist()) for k in roles]
    assert (len({tuple(c) for c in drawn}) == 2) == (map_name == "guard")


def test_the_window_marks_where_each_raider_struck_or_was_caught_once():
    """simulate --gui's marks (built without the window, pybullet DIRECT): one sphere where
    a raider left by a strike or an interception, the PNG's colour for each, never twice."""
    from simulator.colours import LEFT_COLOURS, rgba
    from simulator.steering import mark_new_leavers, window_scene

    scene = window_scene(load_map("guard"), SimConfig(vehicles=4, roles=(2, 2)), gui=False)
    pos = np.arange(12.0).reshape(4, 3)
    try:
        marked = mark_new_leavers(scene, pos, ["flying"] * 4, set())
        assert marked == set() and scene.mark_colours() == []
        fates = ["struck", "intercepted", "crashed", "flying"]
        marked = mark_new_leavers(scene, pos, fates, marked)
        again = mark_new_leavers(scene, pos + 1, fates, marked)  # the same leavers: no more
        assert marked == again == {0, 1} and mark_new_leavers(scene, pos, None, again) == again
        drawn = scene.mark_colours()
    finally:
        scene.close()
    assert drawn == [tuple(np.float32(rgba(LEFT_COLOURS[k])).tolist())
                     for k in ("struck", "intercepted")]  # fmt: skip


def test_the_live_loop_tells_the_window_each_vehicle_s_fate_on_a_guard_mission():
    class Fates(Script):
        def show(self, state, inputs, time, fates):
            self.last = fates

    config = SimConfig(time=60.0, roles=(10, 10), role_max_speed=(2.5, 2.0),
                       role_sensor_radius=(8.0, 12.0))  # fmt: skip
    source = Fates({})
    result, _, _ = fly_steered(
        load_controller("handcoded-guard"), load_map("guard"), config, 0, source
    )
    assert source.last == result.fates and {"struck", "intercepted"} & set(result.fates)
    baseline = Fates({})
    fly_steered(load_controller("handcoded"), load_map("baseline"), CONFIG, 3, baseline)
    assert baseline.last is None
