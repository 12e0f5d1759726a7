"""docs/model.md §7 on a hand-built trajectory, and target sequencing (docs/model.md §5 step 6)."""

import math

import numpy as np
import pytest

from simulator.config import SimConfig
from simulator.fitness import fitness_value, new_tally, results
from simulator.inputs import build_inputs
from simulator.kernels import mission as compiled_mission
from simulator.kernels.mission import accumulate
from simulator.loading import load_controller
from simulator.reference import mission as reference_mission
from simulator.trial import run_trials
from tests.simulator.conftest import controller_path, make_map, swarm

# start (0,0,0) → (3,4,0) → (3,4,12): L = 5 + 12 = 17
WORLD = make_map([(3, 4, 0), (3, 4, 12)], time=0.1)


def test_fitness_of_a_hand_built_two_step_trajectory():
    config = SimConfig()
    scoring = build_inputs(config, WORLD).scoring
    tally = new_tally((1, 2))
    # step 1 ends at t = 0.05: vehicle 1 crashed on the ground, vehicle 0 alive at the origin
    state = swarm([[0, 0, 0], [2, 0, 0]], alive=[True, False], world=WORLD)
    tally.crash_time[0, 1], tally.crash_cause[0, 1] = 0.05, 1
    accumulate(state, scoring, tally)
    # step 2: vehicle 0 reached target 1, now heads for (3, 4, 12), 12 away
    state = swarm([[3, 4, 0], [2, 0, 0]], alive=[True, False], reached=[1, 0], world=WORLD)
    tally.hits[0, 0] = 1  # (what reaching it counts)
    accumulate(state, scoring, tally)
    (r,) = results(tally, state, [7], WORLD, config, 0.1)
    c, d = 0.0 + 0.0, 5.0 + 12.0  # a lone vehicle is its own centre
    cp = 0.1 * 17 * (0.1 - 0.05) / 0.05
    assert (r.seed, r.targets_reached, r.crashes) == (7, 1, 1)
    assert (r.crashes_ground, r.crashes_obstacle, r.crashes_vehicle) == (1, 0, 0)
    assert r.mean_crash_time == pytest.approx(0.05)
    assert r.center_dist == pytest.approx(c)
    assert r.target_dist == pytest.approx(d)
    assert r.crash_penalty == pytest.approx(cp)
    assert r.fitness == pytest.approx((c + d + cp) * (4 - 1) / (4 + 1))


def test_distances_average_over_the_live_and_weigh_by_the_step():
    tally = new_tally((1, 2))
    scoring = build_inputs(SimConfig(dt=0.1), WORLD).scoring  # w = 0.1 / 0.05 = 2
    accumulate(swarm([[0, 0, 0], [6, 8, 0]], world=WORLD), scoring, tally)
    # centre (3, 4, 0): both 5 away; targets (3, 4, 0): 5 and 5 away
    assert tally.center[0] == pytest.approx(2 * 5.0)
    assert tally.target[0] == pytest.approx(2 * 5.0)


@pytest.mark.parametrize(
    "rule", [compiled_mission, reference_mission], ids=["kernels", "reference"]
)
@pytest.mark.parametrize(
    ("over", "expected_c", "expected_d"), [("live", 5.0, 9.0), ("all", 10 / 3, 6.0)]
)
def test_tally_over_the_live_or_every_vehicle(rule, over, expected_c, expected_d):
    # two live vehicles 10 apart (centre between them: 5 each) and one crashed: averaged over
    # the live, or over all three with the crashed adding 0; the centre is the live ones'
    tally = new_tally((1, 3))
    scoring = build_inputs(SimConfig(tally_over=over), WORLD).scoring
    pos, alive = [[0, 0, 0], [6, 8, 0], [50, 0, 0]], [True, True, False]
    rule.accumulate(swarm(pos, alive=alive, reached=[0, 1, 0], world=WORLD), scoring, tally)
    # targets: (3, 4, 0) for the first, 5 away; (3, 4, 12) for the second, 13 away
    assert tally.center[0] == pytest.approx(expected_c)
    assert tally.target[0] == pytest.approx(expected_d)


@pytest.mark.parametrize(
    ("c", "d", "cp", "reached", "n", "g", "expected"),
    [
        (10, 20, 30, 0, 20, 4, 60 * 80 / 81),
        (10, 20, 30, 80, 20, 4, 0.0),  # every target by every vehicle: perfect
        (1, 1, 0, 3, 1, 6, 2 * 3 / 7),
    ],
)
def test_fitness_formula(c, d, cp, reached, n, g, expected):
    assert fitness_value(c, d, cp, reached, n, g) == pytest.approx(expected)


@pytest.mark.parametrize(
    ("c", "d", "cp", "reached", "crashes", "expected"),
    [
        (10, 20, 30, 0, 0, 30 * 80 / 81),  # no crash term inside: CP is not part of it
        (10, 20, 30, 0, 3, 30 * 80 / 81 * 4),  # a factor crashes + 1, whenever they crashed
        (10, 20, 30, 80, 5, 0.0),  # every target by every vehicle: perfect all the same
    ],
)
def test_equation_31(c, d, cp, reached, crashes, expected):
    got = fitness_value(c, d, cp, reached, 20, 4, crashes, "eq31")
    assert got == pytest.approx(expected)


def test_equation_31_ignores_when_a_vehicle_crashed():
    """The thesis's reason for equations 25–26: under equation 31 an early crash costs no more
    than a late one; under equation 25 it costs the time left."""
    config = SimConfig(fitness="eq31")
    figures = {}
    for when in (0.05, 0.1):
        tally = new_tally((1, 2))
        tally.crash_time[0, 1], tally.crash_cause[0, 1] = when, 1
        state = swarm([[0, 0, 0], [2, 0, 0]], alive=[True, False])
        tally.center[0], tally.target[0] = 3.0, 4.0
        early_or_late = {
            rule: results(tally, state, [0], WORLD, SimConfig(fitness=rule), 0.1)[0].fitness
            for rule in ("eq25", "eq31")
        }
        figures[when] = early_or_late
    assert figures[0.05]["eq31"] == figures[0.1]["eq31"] == (3 + 4) * 4 / 5 * 2
    assert figures[0.05]["eq25"] > figures[0.1]["eq25"]
    assert config.fitness == "eq31"


def test_a_trial_without_crashes_has_no_mean_crash_time():
    tally = new_tally((1, 1))
    (r,) = results(tally, swarm([[0, 0, 0]]), [0], WORLD, SimConfig(), 0.1)
    assert (r.crashes, r.mean_crash_time, r.crash_penalty) == (0, None, 0.0)


def test_targets_are_reached_in_order_and_counted_once():
    # one vehicle flying straight along +x at speed 1 from near (0, 5, 0): targets on its
    # line at x = 4 and x = 8 (reached in order), and one behind it never reached
    world = make_map([(4, 5, 0), (8, 5, 0), (-30, 5, 0)], start=(0, 5, 0), time=12.0)
    config = SimConfig(vehicles=1, start_side=1e-9, target_radius=2.5)
    ctl = load_controller(controller_path("keep_velocity"))

    def flight(seed):
        return run_trials(ctl, world, config, seed, 1)[0]

    # headings are random: find a seed whose heading is near +x, by the generator itself
    for seed in range(2000):
        rng = np.random.default_rng(seed)
        rng.uniform(-1, 1, (1, 3))
        h = rng.normal(size=3)
        if h[0] / np.linalg.norm(h) > math.cos(0.2):  # at x = 8: ≤ 8·tan 0.2 = 1.6 off
            break
    else:
        pytest.fail("no seed with a heading near +x")
    result = flight(seed)
    assert result.targets_reached == 2
    assert result.crashes == 0


# issue 21: the missions' fitness, fuel and time, and each mission's step by hand
@pytest.mark.parametrize(
    ("mission", "rule", "expected"),
    [
        ("tracking", "eq25", 10 + 20 + 30),  # no factor of targets reached
        ("recon", "eq25", 10 + 20 + 30),  # d is U there
        ("tracking", "eq31", (10 + 20) * 3),
        ("targets", "eq25", 60 * 78 / 81),
    ],
)
def test_fitness_of_each_mission(mission, rule, expected):
    got = fitness_value(10, 20, 30, 2, 20, 4, crashes=2, rule=rule, mission=mission)
    assert got == pytest.approx(expected)


def test_fuel_and_completion_time_are_optional_fitness_terms():
    tally = new_tally((1, 1))
    tally.center[0], tally.target[0], tally.fuel[0], tally.done[0] = 3.0, 4.0, 50.0, 0.08
    state = swarm([[0, 0, 0]], world=WORLD)
    plain = results(tally, state, [0], WORLD, SimConfig(), 0.1)[0]
    weighed = results(tally, state, [0], WORLD, SimConfig(fuel_weight=2, time_weight=10), 0.1)[0]
    assert (plain.fuel, plain.completion_time) == (50.0, 0.08)
    assert weighed.fitness == pytest.approx(plain.fitness + 2 * 50 + 10 * 0.08)
    tally.done[0] = np.nan  # not done: the flight's end
    assert results(tally, state, [0], WORLD, SimConfig(), 0.1)[0].completion_time == 0.1


ENGINES = [compiled_mission, reference_mission]
SWITCHING = make_map(
    [(0, 0, 0), (9, 9, 9)], time=1.0, events=[{"time": 0.5, "targets": [[5, 0, 0], [6, 0, 0]]}]
)


@pytest.mark.parametrize("rule", ENGINES, ids=["kernels", "reference"])
def test_an_event_makes_the_new_sequence_s_first_every_vehicle_s_target(rule):
    config = SimConfig()
    scoring = build_inputs(config, SWITCHING).scoring
    tally = new_tally((1, 2), scoring, 20)
    state = swarm([[0, 0, 0], [9, 9, 9]], reached=[0, 1], world=SWITCHING)  # at their targets
    rule.mission_step(state, scoring, tally, 9, 0.45)  # before the event: on the first sequence
    assert state.reached.tolist() == [[1, 2]] and np.isnan(tally.done[0])  # an event to come
    rule.mission_step(state, scoring, tally, 10, 0.5)  # the event's step
    assert state.reached.tolist() == [[2, 2]] and state.aim[0].tolist() == [[5, 0, 0]] * 2
    state.pos[0] = [[6, 0, 0], [6, 0, 0]]  # both at the last target of the last sequence
    state.reached[0] = [3, 3]
    state.aim[0] = [[6, 0, 0]] * 2
    rule.mission_step(state, scoring, tally, 11, 0.55)
    assert state.reached.tolist() == [[4, 4]] and tally.done[0] == 0.55
    assert tally.hits.tolist() == [[2, 2]]  # 0 at its target, 1 at its last; then both at 6


TRACKED = make_map(
    [[0, 0, 0]],
    start=(3.0, 4.0, 0.0),
    time=1.0,
    mission={"kind": "tracking", "mission_weight": 2.0},
)


@pytest.mark.parametrize("rule", ENGINES, ids=["kernels", "reference"])
@pytest.mark.parametrize("dt", [0.05, 0.1])
def test_tracking_prices_each_live_vehicle_off_its_target_as_a_lost_one(rule, dt):
    config = SimConfig(dt=dt)
    scoring = build_inputs(config, TRACKED).scoring
    assert scoring.worth == pytest.approx(2.0 * 0.1 * 5.0)  # mission_weight · β · L, L = 5
    tally = new_tally((1, 4), scoring, 20)
    # vehicle 0 on the target, 1 just inside its radius, 2 off it, 3 off it but crashed
    r = config.target_radius
    pos = [[0, 0, 0], [0, r * 0.99, 0], [0, r * 1.5, 0], [9, 9, 9]]
    state = swarm(pos, alive=[True, True, True, False], world=TRACKED)
    rule.mission_step(state, scoring, tally, 1, dt)
    assert tally.within.tolist() == [[1, 1, 0, 0]]
    assert tally.mission[0] == pytest.approx(dt / 0.05 * scoring.worth * 1)  # vehicle 2 alone
    state.alive[0, 0] = False  # a crash: the lost vehicle is CP's, not A's
    state.pos[0, 1] = [0, r * 2, 0]
    rule.mission_step(state, scoring, tally, 2, 2 * dt)
    assert tally.mission[0] == pytest.approx(dt / 0.05 * scoring.worth * (1 + 2))


def test_a_vehicle_off_the_target_costs_what_a_lost_one_costs():
    """§7's balance: a live vehicle that never tracks pays A as a vehicle lost at t = 0
    pays CP (both β · L per 0.05 time units; mission_weight 1)."""
    world = make_map([[0, 0, 0]], start=(3.0, 4.0, 0.0), time=1.0, mission={"kind": "tracking"})
    config = SimConfig()
    tally = new_tally((1, 2))
    tally.mission[0] = build_inputs(config, world).scoring.worth * 1.0 / 0.05  # one away
    tally.crash_time[0, 1], tally.crash_cause[0, 1] = 0.0, 1  # one lost at t = 0
    state = swarm([[0, 0, 9], [0, 0, 0]], alive=[True, False], world=world)
    (r,) = results(tally, state, [0], world, config, 1.0)
    assert r.away == pytest.approx(r.crash_penalty) and r.away > 0
    assert r.fitness == pytest.approx(r.center_dist + r.target_dist + r.away + r.crash_penalty)


@pytest.mark.parametrize("rule", ENGINES, ids=["kernels", "reference"])
def test_cells_within_the_view_radius_of_a_live_vehicle_are_seen_once(rule):
    world = make_map(
        [], time=1.0,
        mission={"kind": "recon", "region": {"min": [0, 0, 0], "max": [10, 2, 2]}, "cell": 2.0,
                 "view_radius": 2.5, "mission_weight": 4.0},
    )  # fmt: skip
    scoring = build_inputs(SimConfig(), world).scoring  # 5 cells, centres (1, 1, 1) … (9, 1, 1)
    assert scoring.worth == pytest.approx(4.0 * 0.1 * world.path_length)  # weight · β · L
    tally = new_tally((1, 2), scoring, 20)
    state = swarm([[3, 1, 1], [9, 1, 1]], alive=[True, False], world=world)
    rule.mission_step(state, scoring, tally, 1, 0.05)
    assert state.seen.tolist() == [[True, True, True, False, False]]  # 1, 3, 5: within 2.5
    # U: the unseen share priced as the n = 2 vehicles' worth, the dead one's included
    assert tally.coverage[0, 0] == 0.6 and tally.mission[0] == pytest.approx(
        scoring.worth * 2 * 0.4
    )
    rule.mission_step(state, scoring, tally, 2, 0.1)
    assert tally.seen_count[0] == 3 and np.isnan(tally.done[0])  # the dead see nothing
    state.pos[0, 0] = [8, 1, 1]
    rule.mission_step(state, scoring, tally, 3, 0.15)
    assert tally.seen_count[0] == 5 and tally.done[0] == 0.15
