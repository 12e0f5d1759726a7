"""The simulate command: summary, JSON contract, files, pictures and its error messages."""

import io
import json

import numpy as np
import pytest
from click.testing import CliRunner

from primitives.serve import serve
from simulator.cli import main
from tests.simulator.conftest import controller_path

QUICK = ["--time", "2", "--trials", "2", "--seed", "3"]
KEYS = {
    "seed",
    "fitness",
    "targets_reached",
    "crashes",
    "center_dist",
    "target_dist",
    "crash_penalty",
    "crashes_ground",
    "crashes_obstacle",
    "crashes_vehicle",
    "mean_crash_time",
}


def run(*args):
    return CliRunner().invoke(main, list(args))


def test_summary_table_has_a_row_per_trial_and_the_mean():
    result = run("handcoded", *QUICK)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert "handcoded" in lines[0] and "baseline" in lines[0]
    assert [line.split()[0] for line in lines[2:4]] == ["3", "4"]
    assert lines[-2].startswith("mean fitness") and lines[-1].startswith("g/o/v: crashes")


def test_json_is_contract_2(tmp_path):
    out = tmp_path / "fitness.json"
    result = run("handcoded", *QUICK, "--json", "--out", str(out))
    obj = json.loads(result.stdout)
    assert json.loads(out.read_text()) == obj
    assert all(set(t) >= KEYS for t in obj["trials"]) and len(obj["trials"]) == 2
    mean = sum(t["fitness"] for t in obj["trials"]) / 2
    assert obj["fitness"] == pytest.approx(mean)
    assert obj["config"]["vehicles"] == 20 and obj["map"]["name"] == "baseline"
    assert list(tmp_path.iterdir()) == [out]  # no temporary file left behind


def test_options_reach_the_simulation():
    obj = json.loads(
        run(
            "handcoded",
            *QUICK,
            "--json",
            "--vehicles",
            "7",
            "--max-speed",
            "1.5",
            "--set",
            "beta=0.3",
            "--dt",
            "0.1",
        ).stdout
    )
    cfg = obj["config"]
    assert (cfg["vehicles"], cfg["max_speed"], cfg["beta"], cfg["dt"]) == (7, 1.5, 0.3, 0.1)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ([controller_path("raises")], "raised ZeroDivisionError: the program divided by zero"),
        ([controller_path("wrong_shape")], "returned shape (20, 2) expected (20, 3)"),
        ([controller_path("unknown_sensor")], "unknown sensor 'getWeather'"),
        (["nowhere.py"], "controller nowhere.py: expected a controller module"),
        (["handcoded", "--map", "atlantis"], "map 'atlantis'"),
        (["handcoded", "--max-speed", "0.5"], "max_speed: expected at least min_speed"),
        (["handcoded", "--set", "gravity=3"], "--set: unknown parameter 'gravity'"),
        (["handcoded", "--set", "beta"], "expected NAME=VALUE"),
        (["handcoded", "--gui"], "--gui: expected a display"),
    ],
)
def test_errors_are_one_line_and_exit_1(args, message, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    result = run(*args, "--time", "1")
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("Error: ") and message in result.stderr
    assert "Traceback" not in result.output


def test_wrong_shape_names_the_controller():
    path = controller_path("wrong_shape")
    assert f"Error: controller {path}: returned shape" in run(path, "--time", "1").stderr


@pytest.mark.parametrize("name", ["not_finite", "keep_velocity", "no_terminals"])
def test_odd_but_valid_controllers_fly(name):
    result = run(controller_path(name), "--time", "2", "--json")
    assert result.exit_code == 0, result.output
    assert np.isfinite(json.loads(result.stdout)["fitness"])


def test_help_says_a_controller_is_python_code():
    text = " ".join(run("--help").stdout.split())
    assert "Python code and is run as such" in text


def test_pictures_and_trace(tmp_path):
    png, gif, trace = tmp_path / "a.png", tmp_path / "a.gif", tmp_path / "t.npz"
    args = ["handcoded", "--time", "1", "--vehicles", "5", "--trials", "2"]
    result = run(*args, "--render", str(png), "--animate", str(gif), "--trace", str(trace))
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:4] == b"\x89PNG" and gif.read_bytes()[:3] == b"GIF"
    with np.load(trace) as data:
        assert data["position"].shape == (21, 2, 5, 3) and data["alive"].shape == (21, 2, 5)
        np.testing.assert_allclose(data["time"][[0, -1]], [0.0, 1.0])


def test_csv_trace_has_a_row_per_vehicle_per_step(tmp_path):
    trace = tmp_path / "t.csv"
    run("handcoded", "--time", "0.5", "--vehicles", "3", "--trace", str(trace))
    lines = trace.read_text().splitlines()
    assert lines[0].startswith("step,time,trial,vehicle,x,y,z") and len(lines) == 1 + 11 * 3


def test_serve_answers_like_the_command_line():
    request = json.dumps({"args": ["handcoded", "--time", "1", "--json"]})
    out = io.StringIO()
    serve(main, io.StringIO(request + "\n" + request + "\n"), out)
    answers = [json.loads(line) for line in out.getvalue().splitlines()]
    assert [a["exit"] for a in answers] == [0, 0]
    assert (
        answers[0]["stdout"]
        == answers[1]["stdout"]
        == run("handcoded", "--time", "1", "--json").stdout
    )


@pytest.mark.parametrize("option", ["--out", "--render", "--trace"])
def test_unwritable_output_is_an_error_not_a_traceback(tmp_path, option):
    target = tmp_path / "no-such-dir" / "file.out"
    result = run("handcoded", "--time", "0.5", option, str(target))
    assert result.exit_code == 1 and "Error: cannot write" in result.stderr
    assert "no-such-dir" in result.stderr


@pytest.mark.parametrize(
    ("args", "name", "n_targets", "time"),
    [([], "baseline", 4, 160.0), (["--map", "map3"], "map3", 6, 260.0)],
)
def test_describe_prints_the_map_and_parameters_without_flying(args, name, n_targets, time):
    result = run("--describe", *args, "--set", "beta=0.3")
    assert result.exit_code == 0, result.output
    obj = json.loads(result.stdout)
    assert obj["map"]["name"] == name and len(obj["map"]["targets"]) == n_targets
    assert obj["map"]["time"] == time and obj["config"]["beta"] == 0.3
    assert obj["map"]["path_length"] > 0 and "trials" not in obj


def test_describe_refuses_an_unknown_map():
    result = run("--describe", "--map", "atlantis")
    assert result.exit_code == 1 and "map 'atlantis'" in result.output
