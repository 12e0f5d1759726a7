"""Parameters: SPEC §8 defaults, presets, layers, checks, and the params.toml round trip."""

import re
import tomllib
from dataclasses import fields

import pytest

from gp.cli_options import params_from_options
from gp.errors import GPError
from gp.params import Params, build, load_file, preset_names, resolve, to_toml


def test_defaults_are_spec_section_8():
    p = Params()
    assert (p.population, p.evaluations, p.trials, p.seed) == (350, 2100, 5, 4357)
    assert (p.init_min_depth, p.init_max_depth, p.init_redraws) == (2, 6, 100)
    assert (p.tournament_size, p.max_depth, p.internal_point_prob) == (7, 17, 0.9)
    assert (p.crossover_prob, p.reproduction_prob, p.mutation_prob) == (0.9, 0.1, 0.0)
    assert (p.map, p.time, p.vehicles, p.primitive_set) == ("baseline", 160.0, 20, "T0")


@pytest.mark.parametrize(
    ("preset", "expected"),
    [
        ("thesis-test5", {"primitive_set": "T0", "population": 350, "evaluations": 2100}),
        ("thesis-test6", {"primitive_set": "T1", "trials": 5, "time": 160.0}),
        ("thesis-table1", {"crossover_prob": 0.1, "reproduction_prob": 0.9}),
        ("quick", {"population": 50, "evaluations": 300, "trials": 3}),
    ],
)
def test_presets(preset, expected):
    params = build(preset)
    for key, value in expected.items():
        assert getattr(params, key) == value


def test_presets_are_listed():
    assert {"thesis-test5", "thesis-test6", "thesis-table1", "quick"} <= set(preset_names())


def test_later_layers_win(tmp_path):
    file = tmp_path / "p.toml"
    file.write_text("population = 30\nevaluations = 90\ntrials = 3\n")
    params = build("quick", file, {"trials": 1, "seed": None})
    assert (params.population, params.evaluations, params.trials) == (30, 90, 1)
    assert params.seed == 4357  # None means "not given"


def test_params_toml_round_trips_every_field(tmp_path):
    params = Params(map='my map "x"', seed=12, pipeline="process", time=20.5)
    file = tmp_path / "params.toml"
    file.write_text(to_toml(params))
    assert resolve(Params(), load_file(file)) == params
    assert set(tomllib.loads(to_toml(params))) == {f.name for f in fields(Params)}


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"populaton": 3}, "unknown parameter 'populaton'"),
        ({"population": "big"}, "population must be int"),
        ({"population": True}, "population must be int"),
        ({"population": 1}, "population must be at least 2"),
        ({"evaluations": 10}, "evaluations must be >= population"),
        ({"primitive_set": "T9"}, "unknown primitive set 'T9'"),
        ({"init_max_depth": 20}, "init_max_depth must be <= max_depth"),
        ({"breed_ahead": 0}, "breed_ahead must be >= 1"),
        ({"pipeline": "fast"}, "pipeline must be 'serve' or 'process'"),
        ({"mutation_prob": -1.0}, "probabilities must be >= 0"),
    ],
)
def test_bad_parameters_say_what_is_wrong(changes, message):
    with pytest.raises(GPError, match=message):
        resolve(Params(), changes)


def test_an_int_is_accepted_for_a_float():
    assert resolve(Params(), {"time": 20}).time == 20.0


@pytest.mark.parametrize(
    ("bad", "message"),
    [
        ("missing.toml", "cannot read parameter file .*missing.toml"),
        ("bad.toml", "parameter file .*bad.toml: not valid TOML"),
    ],
)
def test_bad_parameter_files(tmp_path, bad, message):
    (tmp_path / "bad.toml").write_text("population = = 3\n")
    with pytest.raises(GPError, match=message):
        build(params_file=tmp_path / bad)


def test_unknown_preset():
    with pytest.raises(GPError, match="unknown preset 'nope'"):
        build("nope")


@pytest.mark.parametrize(
    ("settings", "expected"),
    [
        (("breed_ahead=2",), {"breed_ahead": 2}),
        (("time = 20", "map=map2"), {"time": 20.0, "map": "map2"}),
        (('map="a b"',), {"map": "a b"}),
        (("map=1",), {"map": "1"}),  # a str parameter takes the text, whatever it looks like
    ],
)
def test_set_options_are_typed_by_the_parameter(settings, expected):
    params = params_from_options({"settings": settings})
    assert {name: getattr(params, name) for name in expected} == expected


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("seed", "--set: expected NAME=VALUE, got 'seed'"),
        ("seed=1.5", "--set seed: expected an integer, got '1.5'"),
        ("populaton=3", "--set: unknown parameter 'populaton'; expected one of: primitive_set"),
    ],
)
def test_bad_set_options_are_gp_errors(setting, message):
    with pytest.raises(GPError, match=re.escape(message)):
        params_from_options({"settings": (setting,)})
