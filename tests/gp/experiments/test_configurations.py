"""Configurations from files and options, completed by simulate's description of each map."""

import math
import re
import shutil
import sys
from pathlib import Path

import pytest

from gp.errors import GPError
from gp.experiments import configurations
from gp.experiments.compare import Comparison, Contender
from gp.experiments.configurations import is_map_name, load_configurations, parse_inline


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_the_thesis_configurations_use_each_maps_default_time():
    setup = load_configurations("thesis")
    shown = [(c.name, c.map, c.vehicles, c.time, c.targets) for c in setup.configurations]
    assert shown == [
        ("baseline-20", "baseline", 20, 160.0, 4),
        ("map2-20", "map2", 20, 160.0, 4),
        ("map3-20", "map3", 20, 260.0, 6),
        ("baseline-40", "baseline", 40, 160.0, 4),
        ("baseline-60", "baseline", 60, 160.0, 4),
    ]
    assert (setup.trials, setup.max_speed) == (100, {"handcoded": 1.0, "handcoded-unit": 1.0})
    # L from the map's geometry (docs/model.md §4): baseline and map3 agree with the thesis.
    lengths = [c.path_length for c in setup.configurations[:3]]
    assert lengths == pytest.approx([115.58, polyline(MAP2), 167.18], abs=0.005)


MAP2 = [(-15, 30, -15), (15, 0, 15), (-15, 5, 15), (-15, 0, -15), (15, 15, -15)]  # docs/model.md §4


def polyline(points):
    return sum(math.dist(a, b) for a, b in zip(points, points[1:], strict=False))


@pytest.mark.parametrize(
    ("specs", "names"),
    [
        (("baseline",), [("baseline-20", 20, 160.0)]),
        (("map3:40",), [("map3-40", 40, 260.0)]),
        (("map2:60:80", "baseline:5"), [("map2-60-80", 60, 80.0), ("baseline-5", 5, 160.0)]),
    ],
)
@pytest.mark.default_cases(1)
def test_inline_configurations(specs, names):
    setup = parse_inline(specs)
    assert [(c.name, c.vehicles, c.time) for c in setup.configurations] == names


@pytest.mark.parametrize(
    ("specs", "message"),
    [
        (("baseline:x",), "expected MAP"),
        (("baseline:20:30:40",), "expected MAP"),
        (("nowhere",), "nowhere"),
        (("baseline:0",), "vehicles"),
        (("baseline", "baseline:20"), "names must differ"),
    ],
)
def test_bad_inline_configurations_are_refused(specs, message):
    with pytest.raises(GPError, match=message):
        parse_inline(specs)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("trials = 10\n", "configuration"),
        ("[[configuration]]\nmap = 'baseline'\nspeed = 2\n", "unknown field 'speed'"),
        ("[[configuration]]\nvehicles = 20\n", "field 'map'"),
        ("trials = 1\n[[configuration]]\nmap = 'baseline'\n", "trials from 2 to 1,000,000"),
        ("[max_speed]\nhandcoded = -1\n[[configuration]]\nmap = 'baseline'\n", "max_speed"),
        ("[[configuration]]\nmap = 'baseline'\ntime = 0\n", "field 'time'"),
        ("not = [toml", "not valid TOML"),
        ("[[configuration]]\nmap = 'baseline'\nsimulate_settings = 3\n", "simulate_settings"),
        (
            "[[configuration]]\nmap = 'baseline'\nsimulate_settings = 'sensor_noise=-1'\n",
            "sensor_noise",
        ),
        # issue 10: vehicles = 10 was reported (n = 10) while 3 vehicles flew for 5
        (
            "[[configuration]]\nmap = 'baseline'\nvehicles = 10\n"
            "simulate_settings = 'vehicles=3, time=5'\n",
            "configuration 1: simulate_settings: vehicles is gp's own \\(it passes --vehicles "
            "to every simulate\\): expected it as the configuration's vehicles, got 'vehicles=3'",
        ),
        (
            "[[configuration]]\nmap = 'baseline'\nsimulate_settings = 'time=5'\n",
            "time is gp's own .*the configuration's time",
        ),
        (
            "[[configuration]]\nmap = 'baseline'\nsimulate_settings = 'max_speed=1.0'\n",
            "max_speed is gp's own .*\\[max_speed\\] or --max-speed",
        ),
        (
            "[[configuration]]\nmap = 'baseline'\nsimulate_settings = 'beta=0.2, beta=0.3'\n",
            "expected each name once, got beta twice",
        ),
        (
            "[[configuration]]\nmap = 'baseline'\nsimulate_settings = 'betta=0.2'\n",
            "configuration 1: --set: unknown parameter 'betta'",
        ),
    ],
)
def test_bad_configurations_files_are_refused(tmp_path, text, message):
    path = tmp_path / "configs.toml"
    path.write_text(text)
    with pytest.raises(GPError, match=message):
        load_configurations(str(path))


def test_a_map_file_is_found_beside_its_configurations_file(tmp_path):
    shutil.copy(Path("simulator/maps/map3.toml"), tmp_path / "mine.toml")
    (tmp_path / "c.toml").write_text("[[configuration]]\nmap = 'mine.toml'\ntime = 50\n")
    (config,) = load_configurations(str(tmp_path / "c.toml")).configurations
    assert (config.name, config.time, config.targets) == ("mine-20", 50.0, 6)


@pytest.mark.parametrize(
    ("text", "is_name"),
    [("baseline", True), ("map3", True), ("mine.toml", False), ("maps/mine", False),
     ("/abs/m.toml", False), ("./baseline", False)],
)  # fmt: skip
def test_a_plain_word_is_a_map_name_and_anything_else_a_path(text, is_name):
    assert is_map_name(text) is is_name


def test_a_plain_word_beside_the_configurations_file_is_still_the_shipped_map(tmp_path):
    shutil.copy(Path("simulator/maps/map3.toml"), tmp_path / "baseline")  # not a map name
    (tmp_path / "c.toml").write_text("[[configuration]]\nmap = 'baseline'\n")
    (config,) = load_configurations(str(tmp_path / "c.toml")).configurations
    assert (config.map, config.targets, config.time) == ("baseline", 4, 160.0)


@pytest.mark.parametrize(
    ("map_text", "message"),
    [
        ("time = 5\n", r"configuration 1: map file .*bad.toml: field 'start': expected a list"),
        ("not = [toml", r"configuration 1: map file .*bad.toml: not valid TOML"),
    ],
)
def test_a_map_simulate_refuses_is_an_error_with_simulates_message(tmp_path, map_text, message):
    (tmp_path / "bad.toml").write_text(map_text)
    (tmp_path / "c.toml").write_text("[[configuration]]\nmap = 'bad.toml'\n")
    with pytest.raises(GPError, match=message) as caught:
        load_configurations(str(tmp_path / "c.toml"))
    assert "Error:" not in str(caught.value)


def test_an_unknown_map_name_lists_the_shipped_ones():
    with pytest.raises(GPError, match="--config nowhere: map 'nowhere': expected one of baseline"):
        parse_inline(("nowhere",))


@pytest.mark.parametrize(
    ("output", "message"),
    [("not json", "unexpected JSON"), ('{"map": {"time": 5}}', "unexpected JSON.*targets")],
)
def test_a_describe_answer_that_is_not_contract_2_is_an_error(
    tmp_path, monkeypatch, output, message
):
    fake = tmp_path / "simulate"
    fake.write_text(f"#!{sys.executable}\nprint({output!r})\n")
    fake.chmod(0o755)
    monkeypatch.setattr(configurations, "program_path", lambda program: str(fake))
    with pytest.raises(GPError, match=f"--config baseline: simulate --describe.*{message}"):
        parse_inline(("baseline",))


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_each_flight_is_checked_by_simulate_once(monkeypatch):
    described = []
    real = configurations.describe_map

    def counting(map_name, where, vehicles, time, settings=()):
        described.append((map_name, vehicles))
        return real(map_name, where, vehicles, time, settings)

    monkeypatch.setattr(configurations, "describe_map", counting)
    setup = load_configurations("thesis")
    assert len(setup.configurations) == 5
    assert described == [("baseline", 20), ("map2", 20), ("map3", 20), ("baseline", 40),
                         ("baseline", 60)]  # fmt: skip


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("POINT:20", "has path length 0: the normalised fitness divides by it"),  # issue 8
        ("baseline:20:inf", "field 'time': expected a number > 0, got inf"),
        ("baseline:20:0.01", "is 0 steps: expected a simulation of 1 to"),
        ("baseline:100000", "of memory available"),
    ],
)
@pytest.mark.default_cases(2)
def test_a_configuration_simulate_cannot_fly_or_normalise_is_refused_before_flying(
    tmp_path, monkeypatch, spec, message
):
    (tmp_path / "point.toml").write_text("time = 10\nstart = [0, 0, 0]\ntargets = [[0, 0, 0]]\n")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(GPError, match=re.escape(message)):
        parse_inline((spec.replace("POINT", str(tmp_path / "point.toml")),))


def test_a_configurations_simulate_settings_reach_every_chunk_it_flies(tmp_path):
    path = tmp_path / "noisy.toml"
    path.write_text(
        "[[configuration]]\nname = 'noisy'\nmap = 'baseline'\n"
        "simulate_settings = 'sensor_noise=0.1, noise_scale=relative'\n"
        "[[configuration]]\nname = 'clean'\nmap = 'baseline'\n"
    )
    noisy, clean = load_configurations(str(path)).configurations
    assert noisy.settings == ("sensor_noise=0.1", "noise_scale=relative")
    assert (noisy.vehicles, noisy.time) == (20, 160.0)  # gp's own, never a setting's
    assert clean.settings == ()
    contender = Contender("hc", "handcoded", "handcoded")
    args = Comparison((contender,), (noisy,), 2, 0).plan()[0].args(0)
    assert args[args.index("--set") :][:4] == ["--set", "sensor_noise=0.1", "--set",
                                               "noise_scale=relative"]  # fmt: skip
    assert "--set" not in Comparison((contender,), (clean,), 2, 0).plan()[0].args(0)


def contender(roles=(), max_speed=None) -> Contender:
    return Contender("X", "handcoded", "handcoded", max_speed, roles)


@pytest.mark.parametrize(
    ("spec", "contenders", "message"),
    [
        # issue 36: refused only mid-run, with a half-made --out
        ("baseline:4", [contender((3, 2))], "controller X on baseline-4: config roles: expected "
         "counts that sum to the swarm's 4 vehicles, got 3, 2 (sum 5)"),
        ("baseline:4", [contender(max_speed=0.5)],
         "controller X on baseline-4: config max_speed: expected at least min_speed 1.0"),
        ("baseline:5", [contender((3, 2)), contender((4, 2))], "got 4, 2 (sum 6)"),
        ("baseline:5", [contender((3, 2)), contender(max_speed=1.0)], None),
        ("baseline:5", [contender()], None),  # flies the configuration as described
    ],
)  # fmt: skip
@pytest.mark.default_cases(1)
def test_each_controller_s_flight_of_each_configuration_is_checked_before_flying(
    spec, contenders, message
):
    setup = parse_inline((spec,))
    if message is None:
        configurations.check_flights(tuple(contenders), setup.configurations)
        return
    with pytest.raises(GPError, match=re.escape(message)):
        configurations.check_flights(tuple(contenders), setup.configurations)


def test_a_controller_s_flight_is_described_once_and_only_where_it_differs(monkeypatch):
    setup = parse_inline(("baseline:5", "map2:5"))
    described = []
    monkeypatch.setattr(configurations, "describe_map", lambda *args: described.append(args))
    flights = [contender((3, 2)), contender((3, 2)), contender(), contender(max_speed=1.5)]
    configurations.check_flights(tuple(flights), setup.configurations)
    assert sorted(args[0] for args in described) == ["baseline", "baseline", "map2", "map2"]


@pytest.mark.parametrize(
    ("spec", "teams", "mission", "message"),
    [
        ("guard:20", ("roles=10,10",), "guard", None),  # described with the controllers' teams
        ("baseline:20", ("roles=10,10",), "targets", None),  # needs none: described as it is
        ("guard:20", (), None, r"--config guard:20: map guard \(guard\): expected two teams"),
        ("guard:20", ("roles=5,5",), None,  # roles of another size: the first refusal said
         r"--config guard:20: map guard \(guard\): expected two teams"),
    ],
)  # fmt: skip
@pytest.mark.default_cases(2)
def test_a_guard_map_is_described_with_the_teams_its_controllers_bring(
    spec, teams, mission, message
):
    if message:
        with pytest.raises(GPError, match=message):
            parse_inline((spec,), teams)
        return
    (configuration,) = parse_inline((spec,), teams).configurations
    assert configuration.mission == mission
    assert configuration.settings == ()  # the teams are the controllers', not the map's
