"""SimConfig: the SPEC's defaults, saved and rebuilt as a dict, bad values refused."""

import json
import math

import pytest

from simulator.config import SimConfig
from simulator.errors import SimulationError


def test_defaults_are_the_spec_s():
    c = SimConfig()
    assert (c.vehicles, c.time, c.dt, c.sensor_radius, c.beta) == (20, None, 0.05, 8.0, 0.1)
    assert (c.min_speed, c.max_speed, c.max_accel, c.max_turn) == (1.0, 2.0, 2.0, 0.25)
    assert (c.r_crowded, c.r_isolated, c.target_radius, c.start_side) == (1.0, 4.0, 2.5, 6.0)
    assert (c.d_min, c.d_comfort) == (1.5, 3.0)
    assert c.contact_radius == pytest.approx(math.sqrt(0.4**2 + 0.1**2))


def test_round_trip_through_json():
    config = SimConfig(vehicles=40, time=260.0, beta=0.2, neighbour_search="kdtree")
    assert SimConfig.from_dict(json.loads(json.dumps(config.to_dict()))) == config


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"dt": 0.0}, "config dt: expected a positive number, got 0.0"),
        ({"vehicles": -3}, "config vehicles"),
        ({"time": float("nan")}, "config time"),
        ({"max_speed": 0.5}, "max_speed: expected at least min_speed 1.0, got 0.5"),
        ({"neighbour_search": "grid"}, "neighbour_search"),
        ({"engine": "cuda"}, "engine"),
    ],
)
def test_bad_values_are_refused(changes, message):
    with pytest.raises(SimulationError, match=message.replace("(", r"\(")):
        SimConfig(**changes)


@pytest.mark.parametrize(
    ("key", "text", "expected"),
    [("beta", "0.3", 0.3), ("vehicles", "40", 40), ("engine", "numpy", "numpy")],
)
def test_set_from_text(key, text, expected):
    assert getattr(SimConfig().set_from_text(key, text), key) == expected


def test_unknown_key_in_a_saved_dict():
    with pytest.raises(SimulationError, match="unknown parameter 'gravity'"):
        SimConfig.from_dict({"gravity": 9.8})
