"""--set NAME=VALUE: each value typed by the field it sets, bad ones named."""

from dataclasses import dataclass

import pytest

from primitives.settings import field_types, parse_settings, split_setting


@dataclass(frozen=True)
class Target:
    vehicles: int = 20
    time: float | None = None
    beta: float = 0.1
    engine: str = "auto"
    verbose: bool = False
    pair: tuple = ()
    counts: tuple[int, ...] = ()
    weights: tuple[float, ...] = ()


class ProgramError(Exception):
    pass


@pytest.mark.parametrize(
    ("settings", "expected"),
    [
        (["vehicles=40"], {"vehicles": 40}),
        (["vehicles = 1_000"], {"vehicles": 1000}),
        (["time=80"], {"time": 80.0}),
        (["time=1e-3", "beta=.5"], {"time": 0.001, "beta": 0.5}),
        (["engine=numpy"], {"engine": "numpy"}),
        (["engine=1.5"], {"engine": "1.5"}),
        (['engine="a b"', "verbose=true"], {"engine": "a b", "verbose": True}),
        (["engine='x'", "verbose=False"], {"engine": "x", "verbose": False}),
        (["engine=", "beta=1", "beta=2"], {"engine": "", "beta": 2.0}),
        (["counts=15,5"], {"counts": (15, 5)}),
        (["counts = [3, 2, 1]", "weights=0.5,2"], {"counts": (3, 2, 1), "weights": (0.5, 2.0)}),
        (["counts=[]"], {"counts": ()}),
        (["counts=15/5", "weights=2/1.5"], {"counts": (15, 5), "weights": (2.0, 1.5)}),
        ([], {}),
    ],
)
def test_values_take_the_type_of_their_field(settings, expected):
    parsed = parse_settings(settings, Target)
    assert parsed == expected
    assert [type(v) for v in parsed.values()] == [type(v) for v in expected.values()]


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("vehicles", "--set: expected NAME=VALUE, got 'vehicles'"),
        ("=3", "--set: expected NAME=VALUE, got '=3'"),
        ("vehicles=1.5", "--set vehicles: expected an integer, got '1.5'"),
        ("vehicles=true", "--set vehicles: expected an integer, got 'true'"),
        ("time=soon", "--set time: expected a number, got 'soon'"),
        ("beta=", "--set beta: expected a number, got ''"),
        ("verbose=yes", "--set verbose: expected true or false, got 'yes'"),
        ("speed=2", "--set: unknown parameter 'speed'; expected one of: vehicles, time, beta"),
        ("pair=1,2", "--set pair: a field of type"),
        ("counts=15;5", "--set counts: expected comma-separated integers, got '15;5'"),
        ("counts=1.5,2", "--set counts: expected comma-separated integers, got '1.5,2'"),
        ("weights=a", "--set weights: expected comma-separated numbers, got 'a'"),
        ("counts=1,,2", "--set counts: expected comma-separated integers, got '1,,2'"),
    ],
)
def test_bad_settings_are_the_programs_error_saying_what_came(setting, message):
    with pytest.raises(ProgramError) as caught:
        parse_settings([setting], Target, ProgramError)
    assert str(caught.value).startswith(message)


def test_field_types_read_through_optional():
    assert field_types(Target) == {
        "vehicles": int, "time": float, "beta": float, "engine": str, "verbose": bool,
        "pair": tuple, "counts": tuple[int, ...], "weights": tuple[float, ...],
    }  # fmt: skip


@pytest.mark.parametrize(("text", "pair"), [("a=b", ("a", "b")), (" a = b=c ", ("a", "b=c"))])
def test_split_at_the_first_equals_sign(text, pair):
    assert split_setting(text) == pair
