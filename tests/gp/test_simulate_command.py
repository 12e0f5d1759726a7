"""The simulate command line: every float reads back exactly, options only when asked for."""

import click
import pytest

from gp.simulate_command import describe_args, exact, simulate_args

FLOATS = [160.0, 0.1, 1 / 3, 160.0000001, 123456.789012345, 1e-7, 2.0**-1074, 1.5e300, 7]


def value_of(args, option):
    return args[args.index(option) + 1]


@pytest.mark.parametrize("value", FLOATS)
def test_floats_read_back_exactly_as_simulates_float_options_parse_them(value):
    args = simulate_args("c.py", map_name="m", seed=1, trials=1, vehicles=2, time=value,
                         max_speed=value)  # fmt: skip
    for option in ("--time", "--max-speed"):
        assert click.FLOAT.convert(value_of(args, option), None, None) == value
    assert exact(value) == repr(float(value))


def test_the_six_digits_of_g_would_not_read_back():
    assert float(f"{160.0000001:g}") != 160.0000001  # why simulate_args writes repr
    assert float(exact(160.0000001)) == 160.0000001


@pytest.mark.parametrize(
    ("options", "present", "absent"),
    [
        ({}, [], ["--max-speed", "--out", "--json"]),
        ({"max_speed": 1.0}, ["--max-speed"], ["--out", "--json"]),
        ({"out": "r.json"}, ["--out"], ["--max-speed", "--json"]),
        ({"as_json": True}, ["--json"], ["--max-speed", "--out"]),
    ],
)
def test_optional_options_appear_only_when_given(options, present, absent):
    args = simulate_args("c.py", map_name="map3", seed=5, trials=2, vehicles=20, time=260.0,
                         **options)  # fmt: skip
    assert args[0] == "c.py"
    assert (value_of(args, "--map"), value_of(args, "--seed")) == ("map3", "5")
    assert (value_of(args, "--trials"), value_of(args, "--vehicles")) == ("2", "20")
    assert all(option in args for option in present)
    assert not any(option in args for option in absent)


def test_describe_asks_for_the_map_and_what_is_to_fly_on_it():
    assert describe_args("maps/mine.toml") == ["--describe", "--map", "maps/mine.toml",
                                               "--trials", "1"]  # fmt: skip
    assert describe_args("baseline", 40, 80.0, 10)[-4:] == ["--vehicles", "40", "--time", "80.0"]
