"""Whole trials: the compiled engine flies what the numpy reference flies, step by step.

The two engines add their sums in different orders (and numpy's reductions in an order
that depends on the CPU's vector units), so their last bits differ, and a flight of
thousands of steps amplifies any difference: a whole trial cannot be compared between
them at a tolerance that holds on every machine. So the engines fly in lockstep: each step
starts both from the kernels' state, and what one step makes is compared. One step's
arithmetic is a few hundred roundings on values below 10³, a few 1e-11 at most; 1e-9 leaves
a margin of a hundredfold, and a wrong rule moves a value by far more.
"""

from pathlib import Path

import numpy as np
import pytest

from simulator import kernels, reference
from simulator.config import SimConfig
from simulator.fitness import new_tally, results
from simulator.inputs import build_inputs
from simulator.loading import load_controller
from simulator.maps import load_map, parse_map
from simulator.swarm import start_state
from simulator.trial import Flight, row_roles, run_trials, seeded_inputs
from tests.simulator.conftest import OBSTACLE_WORLD, controller_path

TOLERANCE = 1e-9


def new_flight(engine, controller, world, config, seed, trials):
    rngs = [np.random.default_rng(seed + k) for k in range(trials)]
    inputs = build_inputs(config, world)
    state = start_state(rngs, inputs, config)
    inputs = seeded_inputs(inputs, rngs, config.vehicles)
    tally = new_tally(state.alive.shape, inputs.scoring, round(config.time / config.dt))
    roles = row_roles(config, trials, controller.roles)  # a controller of roles: each row's
    return Flight(controller, inputs, state, rngs, tally, engine=engine, row_role=roles)


def copy_into(target, source):
    """``target`` flight's state, tally, generators and static distances set to ``source``'s."""
    for mine, theirs in [
        *zip(target.state, source.state, strict=True),
        *zip(target.tally, source.tally, strict=True),
    ]:
        mine[...] = theirs
    target.static_dist[...] = source.static_dist
    for mine, theirs in zip(target.rngs, source.rngs, strict=True):
        mine.bit_generator.state = theirs.bit_generator.state


def lockstep(controller, world, config, seed=3, trials=2):
    """Both engines, one step at a time from the same state; the crashes counted."""
    ours = new_flight(kernels, controller, world, config, seed, trials)
    theirs = new_flight(reference, controller, world, config, seed, trials)
    crashes = 0
    for step in range(round(config.time / config.dt)):
        copy_into(theirs, ours)
        before = ours.state.alive.sum()
        with np.errstate(all="ignore"):
            for flight in (ours, theirs):
                flight.advance((step + 1) * config.dt)
        a, b = ours.state, theirs.state
        np.testing.assert_array_equal(a.alive, b.alive, err_msg=f"step {step}")
        np.testing.assert_array_equal(a.reached, b.reached, err_msg=f"step {step}")
        np.testing.assert_array_equal(ours.tally.crash_cause, theirs.tally.crash_cause)
        np.testing.assert_allclose(a.pos, b.pos, rtol=0, atol=TOLERANCE, err_msg=f"step {step}")
        np.testing.assert_allclose(a.vel, b.vel, rtol=0, atol=TOLERANCE, err_msg=f"step {step}")
        for mine, other in zip(ours.tally[:2], theirs.tally[:2], strict=True):
            np.testing.assert_allclose(mine, other, rtol=TOLERANCE, err_msg=f"step {step}")
        same_mission(ours, theirs, f"step {step}")
        crashes += before - a.alive.sum()
    return crashes


def same_mission(ours, theirs, where):
    """The missions' part of state and tally: counts exactly, sums and times to rounding."""
    a, b, mine, other = ours.state, theirs.state, ours.tally, theirs.tally
    np.testing.assert_allclose(a.aim, b.aim, rtol=0, atol=TOLERANCE, err_msg=where)
    np.testing.assert_array_equal(a.seen, b.seen, err_msg=where)
    for name in ("hits", "within", "seen_count", "fate"):  # fate: a guard mission's
        np.testing.assert_array_equal(getattr(mine, name), getattr(other, name), err_msg=name)
    for name in ("fuel", "done", "mission", "coverage", "team_center", "team_target", "fate_time"):
        np.testing.assert_allclose(
            getattr(mine, name), getattr(other, name), rtol=TOLERANCE, err_msg=f"{where} {name}"
        )


EARLIER = {"zeta": "capped-acceleration", "center_sign": "toward", "obstacle_sense": "surface"}
UNLIMITED = {"zeta": "eq15-velocity", "max_turn": np.pi, "max_accel": 8.0}  # tests 1–2's flight
POINT_MASS = {"dynamics": "point-mass"}
KINDS = {"roles": (14, 6), "role_max_speed": (2.0, 1.2), "role_sensor_radius": (4.0, 12.0)}
CONES = {"role_cone_radius": (0.1, 0.4), "role_cone_height": (0.8, 1.5)}  # role 1 larger
CASES = [
    ("handcoded", "baseline", SimConfig(time=12.0, max_speed=1.0)),
    ("handcoded", "baseline", SimConfig(time=12.0, max_speed=1.0, **EARLIER)),
    ("handcoded-unit", "baseline", SimConfig(time=20.0, max_speed=1.0, contact_substeps=2)),
    ("handcoded-unit", "baseline", SimConfig(time=12.0, zeta="eq15-velocity", tally_over="all")),
    ("handcoded-unit", "baseline", SimConfig(time=12.0, max_speed=1.0, actuator_noise=0.1)),
    ("appendix_d", "baseline", SimConfig(time=10.0)),
    ("appendix_d", "obstacles", SimConfig(time=10.0, obstacle_sense="surface")),
    ("appendix_d", "obstacles", SimConfig(time=10.0, zeta="eq15-velocity")),
    ("appendix_d", "obstacles", SimConfig(time=10.0, zeta="capped-acceleration")),
    ("appendix_d", "obstacles", SimConfig(time=10.0, ground="penetrable", fitness="eq31")),
    ("handcoded", "baseline", SimConfig(time=12.0, ground="penetrable", **UNLIMITED)),
    ("handcoded-unit", "baseline", SimConfig(time=12.0, **POINT_MASS, wind_x=0.5, gust_sigma=0.5)),
    ("appendix_d", "obstacles", SimConfig(time=10.0, **POINT_MASS, max_thrust=11.0)),
    # issue 22: vehicles of different kinds by role (a one-program controller flies them all)
    ("appendix_d", "obstacles", SimConfig(time=10.0, **KINDS)),
    ("handcoded-unit", "baseline", SimConfig(time=12.0, **KINDS, actuator_noise=0.1)),
    ("appendix_d", "obstacles", SimConfig(time=10.0, **KINDS, zeta="capped-acceleration")),
    ("other_role", "obstacles", SimConfig(time=10.0, **KINDS)),
    ("appendix_d", "obstacles", SimConfig(time=10.0, **KINDS, **CONES)),
    ("handcoded", "baseline", SimConfig(time=12.0, **KINDS, **CONES, cone_extent="breve")),
    ("other_role", "baseline", SimConfig(time=10.0, roles=(10, 10), sensor_noise=0.05)),
    (
        "handcoded",
        "baseline",
        SimConfig(
            time=12.0,
            **POINT_MASS,
            physics_substeps=1,
            wind_z=-2.0,
            drag_quadratic=0.3,
            contact_substeps=3,
        ),
    ),
]


@pytest.mark.parametrize(("controller", "world", "config"), CASES)
@pytest.mark.default_cases(8)
def test_both_engines_make_the_same_step_from_the_same_state(controller, world, config):
    path = controller_path(controller) if controller in ("appendix_d", "other_role") else controller
    world = OBSTACLE_WORLD if world == "obstacles" else load_map(world)
    assert lockstep(load_controller(path), world, config) > 0  # the flights test contact


# issue 21: every mission, in lockstep too (a closed path, a switch of sequence, recon)
PATROL = parse_map(
    {"time": 20.0, "start": [0, 0, 0], "mission": {"kind": "tracking"}, "targets": [
        {"shape": "path", "waypoints": [[4, 2, 0], [4, 2, 8], [-4, 6, 8]], "speed": 1.5,
         "closed": True},
        [0.0, 0.0, 3.0],
        {"shape": "circle", "center": [0, 3, 0], "radius": 5.0, "period": 12.0},
    ],
    "events": [{"time": 6.0, "targets": [[3.0, 2.0, -3.0], [-3.0, 4.0, 0.0]]},
               {"time": 9.0, "targets": [{"shape": "figure8", "center": [0, 2, 0],
                                          "radius": 6.0, "period": 10.0}]}]},
    Path("patrol.toml"),
)  # fmt: skip
MISSION_CASES = [
    ("handcoded", "tracking-circle", SimConfig(time=15.0)),
    ("handcoded-unit", "tracking-figure8", SimConfig(time=15.0, tally_over="all")),
    ("handcoded", "patrol", SimConfig(time=20.0, target_radius=4.0)),
    ("handcoded-unit", "patrol", SimConfig(time=20.0, **POINT_MASS, target_radius=4.0)),
    ("handcoded-recon", "recon-square", SimConfig(time=15.0)),
    ("handcoded-unit-recon", "recon-square", SimConfig(time=15.0, sensor_noise=0.05)),
    ("handcoded", "shifting-goals", SimConfig(time=110.0, dt=0.25, max_accel=8.0)),
]


@pytest.mark.parametrize(("controller", "world", "config"), MISSION_CASES)
@pytest.mark.default_cases(3)
def test_both_engines_fly_each_mission_alike(controller, world, config):
    world = PATROL if world == "patrol" else load_map(world)
    ours = new_flight(kernels, load_controller(controller), world, config, 3, 2)
    theirs = new_flight(reference, load_controller(controller), world, config, 3, 2)
    for step in range(round(config.time / config.dt)):
        copy_into(theirs, ours)
        with np.errstate(all="ignore"):
            for flight in (ours, theirs):
                flight.advance((step + 1) * config.dt)
        np.testing.assert_array_equal(ours.state.reached, theirs.state.reached)
        np.testing.assert_allclose(ours.state.pos, theirs.state.pos, rtol=0, atol=TOLERANCE)
        same_mission(ours, theirs, f"step {step}")
    tally = ours.tally  # the flights test what they are for
    assert tally.fuel.min() > 0
    if world.mission.kind == "recon":
        assert tally.seen_count.min() > 0 and (np.diff(tally.coverage, axis=1) >= 0).all()
    else:
        assert tally.hits.sum() > 0 and tally.within.sum() >= tally.hits.sum()


def fly(engine, controller, world, config, seed, trials):
    flight = new_flight(engine, controller, world, config, seed, trials)
    for step in range(round(config.time / config.dt)):
        flight.advance((step + 1) * config.dt)
    seeds = [seed + k for k in range(trials)]
    return results(flight.tally, flight.state, seeds, world, config, config.time)


def test_run_trials_is_the_kernels_flight():
    ctl, world = load_controller("handcoded"), load_map("baseline")
    config = SimConfig(time=12.0, max_speed=1.0)
    assert run_trials(ctl, world, config, 3, 2) == fly(kernels, ctl, world, config, 3, 2)


def test_the_reference_sees_a_sliver_contact_of_a_cone_and_a_box():
    # found by flying appendix_d on OBSTACLE_WORLD (seed 3, capped-acceleration, step 24):
    # the base disc's rim dips 1.2e-3 into the box's top edge; GJK says touching, sampling
    # the cone finds points inside the box, and plain alternating projections stood 9e-6
    # apart after 50,000 rounds (the sets meet at a grazing angle)
    from simulator.kernels.contact import BOX, CONE, TOUCH, cone_ends, distance
    from simulator.reference import contact

    body = build_inputs(SimConfig(), OBSTACLE_WORLD).body
    x, v = (1.31090001, 1.05138846, 0.10115725), (0.96438398, -0.11395518, 0.23870015)
    tip, base = cone_ends(x, v, body)
    lo, hi = (1.0, -3.0, -1.0), (2.0, 1.0, 1.0)
    assert distance(CONE, tip, base, 0.1, BOX, lo, hi, 0.0, TOUCH) <= TOUCH
    cone = contact.cones(np.array([tip]), np.array([base]), 0.1)
    assert contact.touching(cone, contact.boxes(np.array([lo]), np.array([hi])))[0]


# issue 34: a mission's term outweighs what a swarm saves by not doing the mission
@pytest.mark.parametrize(
    ("doer", "world", "term"),
    [("handcoded-unit-recon", "recon-square", "unseen"), ("handcoded", "tracking-circle", "away")],
)
def test_doing_the_mission_is_worth_more_than_a_vehicle_lost_at_the_start(doer, world, term):
    """Seeing every cell instead of what a straight flight sees (or tracking the target
    instead of flying off) must be worth more than one vehicle lost at t = 0: under the
    earlier recon weight (40 a step) it was worth half of one (docs/model.md §7)."""
    world, config = load_map(world), SimConfig()
    lost = config.beta * world.path_length * world.time / 0.05  # CP of a vehicle lost at 0
    does = run_trials(load_controller(doer), world, config, 0, 5)
    idles = run_trials(load_controller(controller_path("keep_velocity")), world, config, 0, 5)
    gain = np.mean([getattr(t, term) for t in idles]) - np.mean([getattr(t, term) for t in does])
    assert gain > lost
    if term == "unseen":  # it did see more: the term measures the mission
        assert min(t.coverage for t in does) > max(t.coverage for t in idles)
