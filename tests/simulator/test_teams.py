"""A guard mission's bad settings are refused before anything flies: by the map's reader,
by the teams' check, and from simulate with one line and exit 1 (never a traceback)."""

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from simulator import SimConfig, load_controller, load_map, run_trials
from simulator.cli import main
from simulator.errors import SimulationError
from simulator.maps import parse_map
from simulator.teams import check_teams

GUARD = load_map("guard")
TEAMS = SimConfig(roles=(10, 10))


def guard_map(**mission):
    data = {"time": 10.0, "start": [-30, 5, 0], "targets": [[0, 5, 0]],
            "mission": {"kind": "guard", "guard_start": [0, 5, 8], **mission}}  # fmt: skip
    return data


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"mission": {"kind": "guard"}}, "mission.guard_start: expected the guards' start"),
        ({"mission": {"kind": "guard", "guard_start": [0, 5]}},
         "mission.guard_start: expected a list of 3 numbers, got [0, 5]"),
        (guard_map(capture_radius=0)["mission"], "capture_radius: expected a radius > 0"),
        (guard_map(capture_radius=-1)["mission"], "got -1"),
        (guard_map(capture_radius="1")["mission"], "got '1'"),
        (guard_map(capture_radius=True)["mission"], "got True"),
        (guard_map(view_radius=3)["mission"], "unknown field 'view_radius'"),
        ({"events": [{"time": 5, "targets": [[1, 1, 1]]}]}, "expected no events"),
        ({"targets": [{"shape": "circle", "center": [0, 5, 0], "radius": 3, "period": 9}]},
         'a moving target needs mission.kind = "tracking"'),
        ({"targets": []}, "field 'targets': expected a non-empty list"),
    ],
)  # fmt: skip
def test_a_malformed_guard_map_is_refused_with_its_field(change, message):
    data = guard_map()
    if "kind" in change:
        data["mission"] = change
    else:
        data.update(change)
    with pytest.raises(SimulationError, match="map file guard.toml") as caught:
        parse_map(data, Path("guard.toml"))
    assert message in str(caught.value)


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (SimConfig(), "expected two teams, roles = raiders,guards (e.g. --set roles=10,10), "
                      "got no roles"),
        (SimConfig(roles=(5, 10, 5)), "got roles = 5, 10, 5"),
        (TEAMS.replace(fitness="eq31"), "got fitness eq31, fuel_weight 0, time_weight 0"),
        (TEAMS.replace(fuel_weight=1.0), "fuel_weight 1"),
        (TEAMS.replace(time_weight=2.0), "time_weight 2"),
        (TEAMS.replace(start_side=80.0), "farther apart than the start cubes' side 80 plus the "
                                         "capture radius 1.5"),
    ],
)  # fmt: skip
def test_bad_teams_are_refused_saying_what_was_expected(config, message):
    with pytest.raises(SimulationError, match="map guard \\(guard\\): expected") as caught:
        check_teams(config, GUARD)
    assert message in str(caught.value)
    with pytest.raises(SimulationError):  # and before any flight
        run_trials(load_controller("handcoded-guard"), GUARD, config.replace(time=1.0), 0, 1)


def test_a_team_of_none_is_refused_by_the_config():
    with pytest.raises(SimulationError, match=r"config roles: expected vehicle counts \(whole "):
        SimConfig(roles=(0, 20))


def test_good_teams_pass_and_other_maps_need_none():
    check_teams(TEAMS, GUARD)
    check_teams(SimConfig(), load_map("baseline"))


def test_the_enemy_is_sensed_only_on_a_guard_mission():
    with pytest.raises(SimulationError, match=(
        "controller handcoded-guard: senses getClosestEnemy, which the targets mission of map "
        "baseline cannot give \\(it has one team, no enemy\\)"
    )):  # fmt: skip
        run_trials(load_controller("handcoded-guard"), load_map("baseline"), TEAMS, 0, 1)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ([], "map guard (guard): expected two teams, roles = raiders,guards"),
        (["--set", "roles=0,20"], "config roles: expected vehicle counts (whole numbers ≥ 1)"),
        (["--set", "roles=10,10", "--set", "fitness=eq31"], "expected each team's fitness"),
        (["--set", "roles=15,5", "--map", "baseline"], "senses getClosestEnemy, which the"),
        (["--set", "roles=10,10", "--set", "start_side=50"], "a raider could start intercepted"),
    ],
)
def test_simulate_refuses_bad_teams_in_one_line_with_exit_1(args, message):
    result = CliRunner().invoke(main, ["handcoded-guard", "--map", "guard", *args])
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("Error: ") and message in result.stderr
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.output
    assert result.stdout == ""


def test_simulate_reports_each_team_per_trial():
    args = ["handcoded-guard", "--map", "guard", "--set", "roles=10,10", "--trials", "2"]
    result = CliRunner().invoke(main, [*args, "--time", "30"])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[2].split() == ["seed", "raiders_F", "guards_F", "strikes", "caught", "crashes",
                                "g/o/v", "t_crash", "fuel", "t_done"]  # fmt: skip
    assert len([line for line in lines[3:5] if line.split()[0] in ("0", "1")]) == 2
    assert "(the raiders'); the guards'" in lines[5]
    as_json = CliRunner().invoke(main, [*args, "--time", "30", "--json"])
    trials = json.loads(as_json.stdout)["trials"]
    for trial in trials:
        assert [t["team"] for t in trial["teams"]] == ["raiders", "guards"]
        assert trial["strikes"] == trial["teams"][0]["scored"]
        assert trial["interceptions"] == trial["teams"][1]["scored"]


def test_the_learning_environments_refuse_a_guard_mission():
    from simulator.episode import Episode

    with pytest.raises(SimulationError, match="expected a mission of one swarm, got a guard"):
        Episode(GUARD, TEAMS)
