"""SimConfig: the model's defaults, saved and rebuilt as a dict, bad values refused."""

import json
import re

import pytest

from primitives.settings import parse_settings
from simulator.config import SimConfig
from simulator.errors import SimulationError


def test_defaults_are_the_spec_s():
    c = SimConfig()
    assert (c.vehicles, c.time, c.dt, c.sensor_radius, c.beta) == (20, None, 0.05, 8.0, 0.1)
    assert (c.min_speed, c.max_speed, c.max_accel, c.max_turn) == (1.0, 2.0, 2.0, 0.25)
    assert (c.r_crowded, c.r_isolated, c.target_radius, c.start_side) == (1.0, 4.0, 2.5, 6.0)
    assert (c.d_min, c.d_comfort) == (1.5, 3.0)
    assert (c.contact_substeps, c.pair_crash, c.cone_extent) == (1, "one", "midpoint")
    # the thesis's printed readings (docs/model.md §2, §5, §7, §8)
    assert (c.zeta, c.center_sign, c.obstacle_sense, c.tally_over) == (
        "eq15",
        "printed",
        "position",
        "live",
    )
    assert c.cone_offsets == (0.4, 0.4) and c.replace(cone_extent="breve").cone_offsets == (
        0.8,
        0.4,
    )


def test_a_thrust_below_hover_flies_only_when_said_so_and_only_matters_for_a_mass():
    low = {"max_thrust": 9.0, "thrust_below_hover": "allowed"}
    assert SimConfig(dynamics="point-mass", **low).max_thrust == 9.0
    assert SimConfig(max_thrust=9.0).dynamics == "kinematic"  # no mass to hold up


@pytest.mark.parametrize("roles", [(), (30, 10)])
def test_round_trip_through_json(roles):
    config = SimConfig(vehicles=40, time=260.0, beta=0.2, pair_search="grid", pair_crash="both")
    config = config.replace(roles=roles)
    assert SimConfig.from_dict(json.loads(json.dumps(config.to_dict()))) == config
    assert ("roles" in config.to_dict()) == bool(roles)  # a one-program swarm's as before


def test_vehicles_take_their_roles_in_order():
    assert SimConfig(vehicles=5, roles=(3, 2)).vehicle_roles().tolist() == [0, 0, 0, 1, 1]
    assert SimConfig(vehicles=3).vehicle_roles().tolist() == [0, 0, 0]
    assert (
        SimConfig(vehicles=3).role_count,
        SimConfig(vehicles=3, roles=(1, 1, 1)).role_count,
    ) == (1, 3)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"dt": 0.0}, "config dt: expected a positive number, got 0.0"),
        ({"vehicles": -3}, "config vehicles"),
        ({"time": float("nan")}, "config time"),
        ({"max_speed": 0.5}, "max_speed: expected at least min_speed 1.0, got 0.5"),
        ({"pair_search": "kdtree"}, "pair_search: expected one of 'auto', 'all', 'grid'"),
        ({"pair_crash": "none"}, "pair_crash"),
        ({"cone_extent": "sphere"}, "cone_extent"),
        ({"zeta": "eq16"}, "zeta: expected one of 'eq15', 'eq15-velocity', 'capped-acceleration'"),
        ({"center_sign": "away"}, "center_sign: expected one of 'printed', 'toward', got 'away'"),
        ({"obstacle_sense": "centre"}, "obstacle_sense: expected one of 'position', 'surface'"),
        ({"tally_over": "dead"}, "tally_over: expected one of 'live', 'all', got 'dead'"),
        ({"contact_substeps": 0}, "contact_substeps: expected a positive number"),
        ({"contact_substeps": 2.5}, "contact_substeps: expected a whole number, got 2.5"),
        ({"vehicles": True}, "vehicles: expected a whole number"),
        ({"fitness": "eq26"}, "fitness: expected one of 'eq25', 'eq31', got 'eq26'"),
        ({"ground": "soft"}, "ground: expected one of 'solid', 'penetrable', got 'soft'"),
        ({"dynamics": "rigid"}, "dynamics: expected one of 'kinematic', 'point-mass'"),
        ({"mass": 0.0}, "config mass: expected a positive number, got 0.0"),
        ({"mass": -1.0}, "config mass: expected a positive number"),
        ({"drag_linear": -0.1}, "config drag_linear: expected a number ≥ 0, got -0.1"),
        ({"drag_quadratic": float("nan")}, "config drag_quadratic: expected a number ≥ 0"),
        ({"wind_x": float("inf")}, "config wind_x: expected a finite number, got inf"),
        ({"wind_z": float("nan")}, "config wind_z: expected a finite number, got nan"),
        ({"gust_sigma": -1.0}, "config gust_sigma: expected a number ≥ 0"),
        ({"gust_period": 0.0}, "config gust_period: expected a positive number"),
        ({"physics_substeps": 0}, "config physics_substeps: expected a positive number"),
        ({"physics_substeps": 1.5}, "physics_substeps: expected a whole number"),
        (
            {"dynamics": "point-mass", "max_thrust": 9.0},
            "max_thrust: expected at least the hover weight mass · gravity = 9.81, got 9 "
            '(thrust_below_hover = "allowed" to fly vehicles that cannot hover)',
        ),
        ({"dynamics": "point-mass", "mass": 3.0}, "hover weight mass · gravity = 29.43, got 19.62"),
        (
            {"roles": (15, 4)},
            "roles: expected counts that sum to the swarm's 20 vehicles, got 15, 4 (sum 19)",
        ),
        (
            {"roles": (20, 0)},
            "roles: expected vehicle counts (whole numbers ≥ 1), one per role, got (20, 0)",
        ),
        ({"roles": (10.0, 10)}, "roles: expected vehicle counts"),
        ({"roles": (True, 19)}, "roles: expected vehicle counts"),
        ({"roles": [15, 5]}, "roles: expected vehicle counts"),
        ({"roles": (5, 5), "vehicles": 4}, "the swarm's 4 vehicles, got 5, 5 (sum 10)"),
    ],
)
def test_bad_values_are_refused(changes, message):
    with pytest.raises(SimulationError, match=re.escape(message)):
        SimConfig(**changes)


CONE_REFUSED = "expected a cone size of at most 1e+09, as a map's coordinates (a position's"


@pytest.mark.parametrize(
    ("changes", "name", "got"),
    [
        # 1e200 and 1e308 touched nothing (the contact tests' products overflowed to inf)
        # where 1e10 … 1e50 touched everything: one message for every size too large
        ({"cone_height": 1e308}, "cone_height", "1e+308"),
        ({"cone_height": 1e100}, "cone_height", "1e+100"),
        ({"cone_radius": 1e200}, "cone_radius", "1e+200"),
        ({"cone_radius": 1e100}, "cone_radius", "1e+100"),
        ({"cone_radius": 1.1e9}, "cone_radius", "1.1e+09"),
        ({"roles": (10, 10), "role_cone_height": (0.8, 1e308)}, "role_cone_height", "1e+308"),
        ({"roles": (10, 10), "role_cone_radius": (1e308, 0.1)}, "role_cone_radius", "1e+308"),
        ({"roles": (20,), "role_cone_radius": (1e100,)}, "role_cone_radius", "1e+100"),
    ],
)
def test_cones_too_large_for_the_contact_arithmetic_are_refused(changes, name, got):
    with pytest.raises(SimulationError) as caught:
        SimConfig(**changes)
    assert str(caught.value).startswith(f"config {name}: {CONE_REFUSED}")
    assert str(caught.value).endswith(f"got {got}")


@pytest.mark.parametrize(
    "changes",
    [{"cone_height": 1e9}, {"cone_radius": 1e9}, {"roles": (20,), "role_cone_height": (1e9,)}],
)
def test_cones_up_to_the_bound_are_accepted(changes):
    SimConfig(**changes)


@pytest.mark.parametrize(
    ("key", "text", "expected"),
    [
        ("beta", "0.3", 0.3),
        ("vehicles", "40", 40),
        ("pair_crash", "both", "both"),
        ("zeta", "capped-acceleration", "capped-acceleration"),
        ("tally_over", "all", "all"),
        ("contact_substeps", "10", 10),
        ("roles", "15,5", (15, 5)),
        ("roles", "[12, 4, 4]", (12, 4, 4)),
    ],
)
def test_set_from_text(key, text, expected):
    parsed = parse_settings([f"{key}={text}"], SimConfig, SimulationError)
    assert getattr(SimConfig().replace(**parsed), key) == expected


@pytest.mark.parametrize(
    ("setting", "message"),
    [("vehicles=2.5", "--set vehicles: expected an integer"), ("beta", "expected NAME=VALUE")],
)
def test_bad_settings_are_refused(setting, message):
    with pytest.raises(SimulationError, match=message):
        parse_settings([setting], SimConfig, SimulationError)


def test_unknown_key_in_a_saved_dict():
    with pytest.raises(SimulationError, match="unknown parameter 'buoyancy'"):
        SimConfig.from_dict({"buoyancy": 9.8})
