"""Parameters: docs/model.md §9 defaults, presets, layers, checks, the params.toml round trip."""

import math
import os
import re
import tomllib
from dataclasses import fields

import pytest

from gp.cli.options import params_from_options
from gp.errors import GPError
from gp.params import Params, build, load_file, preset_names, resolve, to_toml
from gp.params_check import COEVOLUTION_PRESETS, coevolution_problems


def test_defaults_are_spec_section_8():
    p = Params()
    assert (p.selection, p.islands, p.parsimony, p.max_size) == ("fitness", 1, False, 0)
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
        # the thesis's initial tests (§5.4.1, Tables 6–8)
        ("thesis-test1", {"primitive_set": "test1", "population": 500, "evaluations": 5500}),
        ("thesis-test1", {"trials": 1, "time": 130.0}),
        ("thesis-test2", {"primitive_set": "test1", "population": 350, "trials": 3}),
        ("thesis-test3", {"primitive_set": "T0", "trials": 5, "simulate_settings": "fitness=eq31"}),
        ("thesis-test4", {"primitive_set": "T0", "trials": 5, "simulate_settings": ""}),
        ("nsga2", {"selection": "nsga2", "population": 350, "islands": 1}),
        (
            "islands",
            {
                "islands": 5,
                "population": 70,
                "total_population": 350,
                "migration_interval": 100,
                "migrants": 2,
                "selection": "fitness",
            },
        ),
    ],
)
def test_presets(preset, expected):
    params = build(preset)
    for key, value in expected.items():
        assert getattr(params, key) == value


@pytest.mark.parametrize("test", [1, 2])
def test_tests_1_and_2_fly_through_the_ground_under_equation_31(test):
    settings = dict(s.split("=") for s in build(f"thesis-test{test}").simulate_settings.split(", "))
    assert (settings["fitness"], settings["ground"], settings["zeta"]) == (
        "eq31", "penetrable", "eq15-velocity",
    )  # fmt: skip
    assert float(settings["max_turn"]) == math.pi and float(settings["max_accel"]) == 8.0


def test_presets_are_listed():
    assert {"thesis-test5", "thesis-test6", "thesis-table1", "quick"} <= set(preset_names())


@pytest.mark.parametrize("name", preset_names())
def test_a_preset_is_gp_coevolves_exactly_when_a_coevolution_takes_it(name):
    params = build(name)
    coevolution = name in COEVOLUTION_PRESETS
    assert (not list(coevolution_problems(vars(params)))) == coevolution
    assert (params.map == "guard") == coevolution  # a run of one swarm refuses a guard map
    assert (name in preset_names(coevolution)) and name not in preset_names(not coevolution)


def test_the_layers_are_judged_once_all_are_applied(tmp_path):
    file = tmp_path / "p.toml"
    file.write_text("population = 500\n")  # above quick's 300 evaluations, until the option
    assert build("quick", file, {"evaluations": 1000}).population == 500


def test_a_commands_own_problems_come_before_the_general_ones():
    def coevolution(values):
        yield f"evaluations: expected at least {2 * values['population']}"

    with pytest.raises(GPError, match="^mine: evaluations: expected at least 100$"):
        build(options={"population": 50, "evaluations": 10}, first=coevolution, what="mine")


def test_later_layers_win(tmp_path):
    file = tmp_path / "p.toml"
    file.write_text("population = 30\nevaluations = 90\ntrials = 3\n")
    params = build("quick", file, {"trials": 1, "seed": None})
    assert (params.population, params.evaluations, params.trials) == (30, 90, 1)
    assert params.seed == 4357  # None means "not given"


@pytest.mark.parametrize("map_name", ['my map "x"', "maps/a\nb\\c\t.toml", "carte\x7f\x01é"])
@pytest.mark.parametrize("roles", [(), (12, 8)])
def test_params_toml_round_trips_every_field(tmp_path, map_name, roles):
    params = Params(map=map_name, seed=12, pipeline="process", time=20.5)
    params = params.replace(trees=max(len(roles), 1), roles=roles)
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
        ({"population": 1}, "population: expected an integer from 2 to 1,000,000, got 1"),
        ({"population": 10**7}, "population: expected an integer from 2 to"),
        (
            {"evaluations": 10},
            "evaluations: expected an integer from the population (350) to",
        ),
        # issue 33: replacement, program memory, clone retries and the champion
        ({"replacement": "worst"}, "replacement: expected 'uniform' or 'tournament-worst', got"),
        (
            {"replacement": "tournament-worst", "selection": "nsga2"},
            "replacement: selection nsga2 removes the worst of the N + 1 itself",
        ),
        ({"replacement_size": 0}, "replacement_size: expected an integer from 1 to"),
        ({"clone_retries": -1}, "clone_retries: expected an integer from 0 to"),
        ({"memory_trials": -5, "program_memory": True}, "memory_trials: expected an integer"),
        ({"memory_trials": 25}, "memory_trials: counts the trials of program_memory"),
        ({"champions": 0}, "champions: expected an integer from 1 to 1,000, got 0"),
        ({"champion_trials": 0}, "champion_trials: expected an integer from 1 to"),
        ({"copy_fitness": "yes"}, "copy_fitness must be bool"),
        # issue 12: selection and the island model
        ({"selection": "pareto"}, "selection: expected 'fitness' or 'nsga2', got 'pareto'"),
        ({"islands": 0}, "islands: expected an integer from 1 to 10,000, got 0"),
        (
            {"islands": 7},
            "evaluations: expected an integer from the population × islands (2,450) to",
        ),
        (
            {"islands": 4, "population": 300_000, "evaluations": 2_000_000},
            "population × islands: expected at most 1,000,000 trees, got 1,200,000",
        ),
        ({"migration_interval": 0}, "migration_interval: expected an integer from 1 to"),
        ({"migrants": 351}, "migrants: expected an integer from 0 to 350, got 351"),
        ({"migrants": -1}, "migrants: expected an integer from 0 to 350, got -1"),
        ({"primitive_set": "T9"}, "unknown primitive set 'T9'"),
        ({"init_max_depth": 20}, "init_max_depth: expected an integer from 2 to 17, got 20"),
        ({"breed_ahead": 0}, "breed_ahead: expected an integer from 1 to"),
        ({"pipeline": "fast"}, "pipeline: expected 'serve' or 'process', got 'fast'"),
        ({"mutation_prob": -1.0}, "mutation_prob: expected a probability from 0 to 1, got -1.0"),
        # issue 8, item 6: each was accepted, or ignored, or a traceback later
        ({"worst_fitness": -1.0}, "worst_fitness: expected a finite number > 0"),
        ({"worst_fitness": math.inf}, "worst_fitness: expected a finite number > 0"),
        ({"max_speed": -3.0}, "max_speed: expected a finite number > 0 (or 0: the simulator"),
        ({"internal_point_prob": -1.0}, "internal_point_prob: expected a probability"),
        ({"mutation_depth": 0}, "mutation_depth: expected an integer from 1 to 17, got 0"),
        ({"init_redraws": -5}, "init_redraws: expected an integer from 0 to"),
        ({"seed": -1}, "seed: expected an integer from 0 to"),
        ({"time": -1.0}, "time: expected a finite number > 0, got -1.0"),
        ({"time": math.nan}, "time: expected a finite number > 0, got nan"),
        ({"vehicles": 0}, "vehicles: expected an integer from 1 to"),
        ({"timeout": math.inf}, "timeout: expected a finite number > 0"),
        ({"max_depth": 1000}, "max_depth: expected an integer from 1 to 100"),
        ({"validation_trials": -1}, "validation_trials: expected an integer from 0 to 10,000"),
        ({"workers": 5000}, "workers: expected an integer from 0 to 1,024, got 5000"),
        # issue 9: probabilities that do not sum to 1 were silently rescaled
        (
            {"mutation_prob": 0.1},
            "crossover_prob + reproduction_prob + mutation_prob: expected a sum of 1 (they are "
            "not rescaled), got 0.9 + 0.1 + 0.1 = 1.1",
        ),
        # issue 10: simulate_settings overrode what gp passes simulate and records
        (
            {"simulate_settings": "sensor_noise=0.1, time=5"},
            "simulate_settings: time is gp's own (it passes --time to every simulate): "
            "expected it as the parameter time, got 'time=5'",
        ),
        ({"simulate_settings": " vehicles = 3"}, "vehicles is gp's own (it passes --vehicles"),
        ({"simulate_settings": "max_speed=3"}, "max_speed is gp's own (it passes --max-speed"),
        (
            {"simulate_settings": "sensor_noise=0.05, sensor_noise=0.1"},
            "simulate_settings: expected each name once, got sensor_noise twice "
            "('sensor_noise=0.05', 'sensor_noise=0.1')",
        ),
        (
            {"simulate_settings": "sensor_noise"},
            "simulate_settings: expected NAME=VALUE, ..., got 'sensor_noise'",
        ),
        ({"simulate_settings": "=0.1"}, "expected NAME=VALUE, ..., got '=0.1'"),
        # issue 22: individuals of several trees, one role each
        ({"trees": 0}, "trees: expected an integer from 1 to 64, got 0"),
        ({"trees": 65}, "trees: expected an integer from 1 to 64, got 65"),
        ({"trees": 2}, "roles: expected 2 counts (trees = 2: one role per tree), got none"),
        (
            {"trees": 2, "roles": [15, 3, 2]},
            "roles: expected 2 counts (trees = 2: one role per tree), got [15, 3, 2]",
        ),
        (
            {"trees": 2, "roles": [15, 4]},
            "roles: expected counts that sum to vehicles = 20, got [15, 4] (sum 19)",
        ),
        (
            {"trees": 2, "roles": [20, 0]},
            "roles: expected vehicle counts ≥ 1, one per tree, got [20, 0]",
        ),
        ({"trees": 2, "roles": "15,5"}, "roles must be a list of int, got '15,5'"),
        ({"trees": 2, "roles": [15.0, 5]}, "roles must be a list of int, got [15.0, 5]"),
        ({"trees": 2, "roles": [True, 19]}, "roles must be a list of int"),
        (
            {"primitive_set": "roles"},
            "primitive_set roles: its getClosestOtherRole senses a swarm of roles: expected "
            "roles (e.g. --set roles=15,5), got none",
        ),
        (
            {"trees": 2, "roles": [15, 5], "simulate_settings": "roles=10"},
            "simulate_settings: roles is gp's own (it passes --set roles=… to every simulate): "
            "expected it as the parameter roles, got 'roles=10'",
        ),
        # issue 21: objectives and fitness terms
        ({"objectives": ["crashes", "speed"]}, "objectives: expected names among crashes,"),
        ({"objectives": ["fuel"]}, "objectives: expected two or more distinct names"),
        ({"objectives": ["fuel", "fuel"]}, "objectives: expected two or more distinct names"),
        ({"objectives": "fuel"}, "objectives must be a list of str, got 'fuel'"),
        (
            {"fitness_terms": "fuel"},
            "fitness_terms: expected fuel=WEIGHT or completion_time=WEIGHT, got 'fuel'",
        ),
        (
            {"fitness_terms": "altitude=3"},
            "fitness_terms: expected fuel=WEIGHT or completion_time=WEIGHT, got 'altitude=3'",
        ),
        ({"fitness_terms": "fuel=-1"}, "fitness_terms: fuel: expected a weight (a number ≥ 0)"),
        ({"fitness_terms": "fuel=x"}, "fitness_terms: fuel: expected a weight (a number ≥ 0)"),
        ({"fitness_terms": "fuel=inf"}, "fitness_terms: fuel: expected a weight"),
        ({"fitness_terms": "fuel=1, fuel=2"}, "fitness_terms: fuel: expected it once"),
        (
            {"simulate_settings": "time_weight=2"},
            "simulate_settings: time_weight is set by gp's fitness_terms",
        ),
    ],
)
def test_bad_parameters_say_what_is_wrong(changes, message):
    with pytest.raises(GPError, match=re.escape(message)):
        resolve(Params(), changes)


@pytest.mark.parametrize(
    "settings",
    ["", "sensor_noise=0.05, actuator_noise=0.05", " dt = 0.1 ,", "noise_scale=relative"],
)
def test_simulate_settings_of_what_gp_does_not_set_are_accepted(settings):
    assert resolve(Params(), {"simulate_settings": settings}).simulate_settings == settings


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
        (("trees=2", "roles=15,5"), {"trees": 2, "roles": (15, 5)}),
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


@pytest.mark.parametrize(
    ("given", "base", "expected"),
    [
        ("maps/mine.toml", "CWD", "CWD/maps/mine.toml"),
        ("../mine.toml", "CWD", "mine.toml"),
        ("/abs/mine.toml", "CWD", "/abs/mine.toml"),
        ("map3", "CWD", "map3"),  # a shipped map's name stays a name
    ],
)
def test_a_map_file_given_as_an_option_is_stored_absolute(tmp_path, monkeypatch, given, base,
                                                           expected):  # fmt: skip
    cwd = tmp_path / "work"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    params = build(options={"map": given})
    want = expected.replace("CWD", str(cwd))
    assert params.map == (want if os.path.isabs(want) or want == "map3" else str(tmp_path / want))


def test_a_map_file_in_a_parameter_file_is_relative_to_that_file(tmp_path, monkeypatch):
    folder = tmp_path / "experiment"
    folder.mkdir()
    (folder / "p.toml").write_text('map = "maps/mine.toml"\n')
    monkeypatch.chdir(tmp_path)
    assert build(params_file=folder / "p.toml").map == str(folder / "maps" / "mine.toml")


def test_fitness_terms_and_objectives_reach_simulate_and_the_run():
    from gp.evaluation.individual import simulate_settings

    params = Params().replace(
        fitness_terms="fuel=0.01, completion_time=5", objectives=["crashes", "fuel"]
    )
    assert simulate_settings(params)[-2:] == ("fuel_weight=0.01", "time_weight=5.0")
    assert params.objective_names == ("crashes", "fuel")
    assert Params().objective_names == ("crashes", "center_dist", "target_dist", "targets_reached")
