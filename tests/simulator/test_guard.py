"""A guard mission (issue 35): two teams' senses, interception, strikes, each team's tally
and the end of a trial, by hand-made cases on both engines; whole flights in lockstep."""

import numpy as np
import pytest

from simulator import SimConfig, load_controller, load_map, run_trials
from simulator.fitness import new_tally
from simulator.inputs import build_inputs
from simulator.kernels import SENSE_ROWS
from simulator.kernels.guard import INTERCEPTED, STRUCK
from tests.simulator.conftest import make_map, swarm
from tests.simulator.test_trial import lockstep

TARGET = (0.0, 20.0, 0.0)  # far above the ground: nothing here crashes
WORLD = make_map(
    [TARGET], start=(-30, 20, 0), mission={"kind": "guard", "guard_start": [15, 20, 0]}
)
EAST = (1.0, 0.0, 0.0)  # every vehicle flies east at 1: the gaps between them hold exactly


def inputs_of(roles, **settings):
    return build_inputs(SimConfig(vehicles=sum(roles), roles=roles, **settings), WORLD)


def step(engine, pos, roles=(2, 2), alive=None, **settings):
    """One step of 0.05 from ``pos`` (each vehicle flying EAST) on WORLD: state, tally."""
    inputs = inputs_of(roles, **settings)
    state = swarm(pos, vel=[EAST] * len(pos), alive=alive, world=WORLD)
    tally = new_tally(state.alive.shape, inputs.scoring, 200)
    table = np.zeros((len(SENSE_ROWS), len(pos), 3))
    wants = np.zeros(len(SENSE_ROWS), bool)
    pairs = engine.sense_step(state, inputs, False, wants, table)
    static = engine.static_distances(state.pos.reshape(-1, 3), inputs.solids)
    desired = state.vel.reshape(-1, 3).copy()
    engine.fly_step(state, desired, inputs, *pairs, 0.05, static, tally)
    return state, tally


def west(x, y, z=0.0):
    """Where a vehicle starts to be at (x, y, z) after the step EAST (x − 0.05 + 0.05 is x)."""
    return (x - 0.05, y, z)


FAR = west(-20, 20)  # a raider no guard nor target is near
GUARD_FAR = west(20, 20)


# --- interception: a live raider within capture_radius (≤) of a live guard
@pytest.mark.parametrize(
    ("gap", "alive", "caught"),
    [
        (1.4, None, True),
        (1.5, None, True),  # the radius itself: within
        (1.6, None, False),
        (1.0, [True, True, False, True], False),  # a crashed guard intercepts nobody
    ],
)
def test_a_raider_within_the_capture_radius_of_a_guard_is_intercepted(engine, gap, alive, caught):
    raider, guard = west(-10, 20), west(-10, 20 + gap)
    state, tally = step(engine, [raider, FAR, guard, GUARD_FAR], alive=alive)
    assert state.alive[0, 0] == (not caught)
    assert tally.fate[0, 0] == (INTERCEPTED if caught else 0)
    assert tally.fate_time[0, 0] == 0.05 if caught else np.isnan(tally.fate_time[0, 0])
    assert state.alive[0, 2] == (alive is None)  # the guard flies on
    assert (tally.crash_cause == 0).all()  # an interception is no crash
    assert (tally.fate[0, 1:] == 0).all()


def test_a_raider_near_two_guards_is_intercepted_once(engine):
    pos = [west(-10, 20), FAR, west(-10, 21), west(-10, 19)]
    _, tally = step(engine, pos)
    assert tally.fate[0].tolist() == [INTERCEPTED, 0, 0, 0]


def test_a_guard_is_never_intercepted_nor_a_raider_by_a_raider(engine):
    pos = [west(-10, 20), west(-10, 21), west(10, 20), west(10, 21)]  # raiders and guards paired
    state, tally = step(engine, pos)
    assert state.alive.all() and (tally.fate == 0).all()


# --- strikes: a live raider within target_radius (≤) of a target
@pytest.mark.parametrize(("gap", "struck"), [(2.4, True), (2.5, True), (2.6, False)])
def test_a_raider_within_the_target_radius_strikes(engine, gap, struck):
    pos = [west(0, 20 + gap), FAR, GUARD_FAR, west(20, 25)]
    state, tally = step(engine, pos)
    assert state.alive[0, 0] == (not struck)
    assert tally.fate[0, 0] == (STRUCK if struck else 0)
    assert (tally.crash_cause == 0).all()


def test_a_guard_at_the_target_strikes_nothing(engine):
    state, tally = step(engine, [FAR, west(-20, 25), west(0, 20), GUARD_FAR])
    assert state.alive.all() and (tally.fate == 0).all()


def test_interception_comes_before_the_strike(engine):
    pos = [west(0, 22), FAR, west(0, 23), GUARD_FAR]  # 2 from the target, 1 from a guard
    _, tally = step(engine, pos)
    assert tally.fate[0, 0] == INTERCEPTED


# --- the end of a trial, and each team's tally
def test_a_trial_ends_when_no_raider_is_left_and_its_guards_retire(engine):
    pos = [west(0, 22), west(-10, 20), west(-10, 21), GUARD_FAR]  # one strikes, one is caught
    state, tally = step(engine, pos)
    assert tally.fate[0].tolist() == [STRUCK, INTERCEPTED, 0, 0]
    assert tally.done[0] == 0.05
    assert not state.alive.any()  # the guards retired
    assert np.isnan(tally.crash_time).all()  # not crashed


def test_a_trial_with_a_raider_left_goes_on(engine):
    state, tally = step(engine, [west(0, 22), FAR, GUARD_FAR, west(20, 25)])
    assert np.isnan(tally.done[0]) and state.alive[0, 1:].all()


def test_each_team_s_c_and_d_are_its_own_vehicles(engine):
    pos = [west(-10, 20), west(-10, 24), west(10, 20, 5), west(10, 20, -5)]
    _, tally = step(engine, pos)
    raiders = np.array([(-10, 20, 0), (-10, 24, 0)], float)
    guards = np.array([(10, 20, 5), (10, 20, -5)], float)
    for team, rows in enumerate((raiders, guards)):
        centre = rows.mean(axis=0)
        c = np.linalg.norm(rows - centre, axis=1).mean()
        d = np.linalg.norm(rows - np.array(TARGET), axis=1).mean()
        assert tally.team_center[0, team] == pytest.approx(c, rel=1e-12)
        assert tally.team_target[0, team] == pytest.approx(d, rel=1e-12)
    assert tally.center[0] == 0 and tally.target[0] == 0  # the swarm's own are not kept


# --- senses: friends within the team, getClosestEnemy across it
SENSED = [(0, 20, 0), (1.8, 20, 0), (10, 20, 0), (0, 21, 0), (0, 21, 1.5)]  # r0 r1 r2 g3 g4
RAIDER_VEL, GUARD_VEL = (1.0, 0.0, 0.0), (0.0, 0.0, 1.5)
EXPECTED = {  # vehicle: value; raiders sense within 2, guards within 8
    "myClosestNeighbor": {0: (1.8, 0, 0), 2: (0, 0, 0), 3: (0, 0, 1.5)},
    "getCenterNeighbors": {0: (1.8, 0, 0), 2: (0, 0, 0), 3: (0, 0, 1.5)},
    "getAvgVelocity": {0: RAIDER_VEL, 2: (0, 0, 0), 3: GUARD_VEL},
    # r1's nearest guard is 2.06 away, beyond its 2; g3 sees every raider, r0 nearest
    "getClosestEnemy": {0: (0, 1, 0), 1: (0, 0, 0), 2: (0, 0, 0), 3: (0, -1, 0)},
}


def sense(engine, world, name):
    config = SimConfig(vehicles=5, roles=(3, 2), role_sensor_radius=(2.0, 8.0))
    inputs = build_inputs(config, world)
    vel = [RAIDER_VEL] * 3 + [GUARD_VEL] * 2
    state = swarm(SENSED, vel=vel, world=world)
    wants = np.array([row == name for row in SENSE_ROWS])
    table = np.zeros((len(SENSE_ROWS), len(SENSED), 3))
    engine.sense_step(state, inputs, False, wants, table)
    return table[SENSE_ROWS.index(name)]


@pytest.mark.parametrize("name", EXPECTED)
def test_a_team_senses_its_own_as_neighbours_and_the_other_as_enemies(engine, name):
    got = sense(engine, WORLD, name)
    for vehicle, value in EXPECTED[name].items():
        np.testing.assert_allclose(got[vehicle], value, atol=1e-12, err_msg=f"vehicle {vehicle}")


def test_sensing_the_other_role_and_the_enemy_together_gives_each_as_alone(engine):
    config = SimConfig(vehicles=5, roles=(3, 2), role_sensor_radius=(2.0, 8.0))
    inputs = build_inputs(config, WORLD)
    rows = ("getClosestOtherRole", "getClosestEnemy")
    state = swarm(SENSED, vel=[RAIDER_VEL] * 3 + [GUARD_VEL] * 2, world=WORLD)
    both = np.zeros((len(SENSE_ROWS), len(SENSED), 3))
    engine.sense_step(state, inputs, False, np.array([r in rows for r in SENSE_ROWS]), both)
    for name in rows:
        i = SENSE_ROWS.index(name)
        assert both[i].tolist() == sense(engine, WORLD, name).tolist(), name
    assert both[SENSE_ROWS.index(rows[1])].any()


def test_off_a_guard_map_the_neighbours_are_of_any_role(engine):
    roles_world = make_map([TARGET])
    assert sense(engine, roles_world, "myClosestNeighbor")[0].tolist() == [0.0, 1.0, 0.0]


# --- whole flights
GUARD = load_map("guard")
TEAMS = SimConfig(time=20.0, roles=(10, 10), role_max_speed=(2.5, 2.0),
                  role_sensor_radius=(8.0, 12.0))  # fmt: skip


def test_both_engines_fly_the_hand_coded_teams_alike():
    world = make_map([TARGET], start=(-12, 20, 0), time=20.0,
                     mission={"kind": "guard", "guard_start": [0, 20, 6]})  # fmt: skip
    assert lockstep(load_controller("handcoded-guard"), world, TEAMS) > 0  # raiders left


def test_the_shipped_guard_map_flies_and_scores_both_teams():
    (result,) = run_trials(
        load_controller("handcoded-guard"), GUARD, TEAMS.replace(time=60.0), 0, 1
    )
    assert result.strikes + result.interceptions > 0
    assert result.targets_reached == result.strikes
    raiders, guards = result.teams
    assert (raiders["team"], guards["team"]) == ("raiders", "guards")
    assert result.fitness == raiders["fitness"]
    assert raiders["scored"] == result.strikes and guards["scored"] == result.interceptions


def test_a_program_sensing_the_enemy_flies_the_same_compiled_or_step_by_step(tmp_path):
    from converter import convert_text

    path = tmp_path / "teams.py"
    path.write_text(convert_text(
        "Tree 0:\n(vSub getTargetPosition getClosestEnemy)\n"
        "Tree 1:\n(vAdd getClosestEnemy (vMult myClosestNeighbor unitVector))\n"
    ))  # fmt: skip
    ctl = load_controller(path)
    config = TEAMS.replace(time=30.0, sensor_noise=0.05)
    compiled = run_trials(ctl, GUARD, config, 2, 2)
    stepwise = run_trials(ctl, GUARD, config, 2, 2, lambda step, state: None)
    assert compiled == stepwise
    assert any(r.interceptions or r.strikes for r in compiled)
