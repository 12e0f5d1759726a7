"""The simulate command: summary, JSON contract, files, pictures and its error messages."""

import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from primitives.serve import serve
from simulator.cli import main
from simulator.loading import SHIPPED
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


def table(*args):
    """simulate's table: its header, then {column: [each trial's cell]}, then the rest."""
    result = run(*args)
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    at = next(i for i, line in enumerate(lines) if line.split()[:1] == ["seed"])
    end = next(i for i, line in enumerate(lines) if line.startswith("mean fitness"))
    rows = [line.split() for line in lines[at + 1 : end]]
    columns = {title: [row[k] for row in rows] for k, title in enumerate(lines[at].split())}
    return lines[:at], columns, lines[end:]


def test_summary_table_has_a_row_per_trial_and_the_mean():
    head, columns, rest = table("handcoded", *QUICK)
    assert head == ["controller handcoded on map baseline (targets): 2 trial(s) of 20 vehicles, "
                    "2 time units, dt 0.05"]  # fmt: skip
    assert columns["seed"] == ["3", "4"]
    assert rest[0].startswith("mean fitness") and rest[1].startswith("g/o/v: crashes")


def test_summary_shows_fuel_and_completion_time_on_every_map():
    _, columns, rest = table("handcoded", *QUICK, "--seed", "0")
    obj = json.loads(run("handcoded", *QUICK, "--seed", "0", "--json").stdout)
    assert columns["fuel"] == [f"{t['fuel']:.1f}" for t in obj["trials"]]
    assert columns["t_done"] == [f"{t['completion_time']:.1f}" for t in obj["trials"]]
    assert "fuel: Σ‖a‖·dt" in "\n".join(rest)


def test_summary_of_a_recon_map_shows_coverage_and_unseen_not_targets():
    head, columns, rest = table("handcoded-recon", "--map", "recon-square", *QUICK)
    obj = json.loads(run("handcoded-recon", "--map", "recon-square", *QUICK, "--json").stdout)
    assert "(recon)" in head[0]
    assert "targets" not in columns and "target_dist" not in columns
    assert columns["coverage"] == [f"{100 * t['coverage']:.1f}%" for t in obj["trials"]]
    assert columns["unseen"] == [f"{t['unseen']:.1f}" for t in obj["trials"]]
    assert {"fuel", "t_done", "center_dist", "crash_pen"} <= set(columns)
    assert "unseen: U, in D's place" in "\n".join(rest)


def test_summary_of_a_tracking_map_shows_the_share_within_the_radius():
    _, columns, _ = table("handcoded", "--map", "tracking-circle", *QUICK)
    obj = json.loads(run("handcoded", "--map", "tracking-circle", *QUICK, "--json").stdout)
    shares = [sum(t["within_target"]) / len(t["within_target"]) for t in obj["trials"]]
    assert columns["within"] == [f"{100 * s:.1f}%" for s in shares]
    assert {"targets", "target_dist"} <= set(columns) and "coverage" not in columns


def test_summary_header_names_every_parameter_not_at_its_default():
    head, _, _ = table("handcoded", *QUICK, "--max-speed", "1.5", "--set", "dynamics=point-mass",
                       "--set", "roles=15/5", "--set", "beta=0.1")  # fmt: skip
    assert head[1] == "set: max_speed=1.5, dynamics=point-mass, roles=15/5"  # beta: its default
    head, _, _ = table("handcoded", *QUICK, "--vehicles", "7")
    assert len(head) == 1 and "of 7 vehicles" in head[0]  # the header's own: no set line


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
        (["handcoded", "--set", "buoyancy=3"], "--set: unknown parameter 'buoyancy'"),
        (["handcoded", "--set", "dynamics=point-mass", "--set", "mass=0"], "config mass: expected"),
        (["handcoded", "--set", "wind_x=inf"], "config wind_x: expected a finite number, got inf"),
        (["handcoded", "--set", "beta"], "expected NAME=VALUE"),
        (["handcoded", "--map", "recon-square"], "senses getTargetPosition, which the recon"),
        (["handcoded-recon"], "senses getNearestUnseen, which the targets mission of map base"),
        (["handcoded", "--set", "fuel_weight=-1"], "config fuel_weight: expected a number ≥ 0"),
        # cones that touched nothing: their contact tests overflowed to inf
        (["handcoded", "--set", "cone_height=1e308"], "cone_height: expected a cone size of at"),
        (["handcoded", "--set", "roles=20", "--set", "role_cone_radius=1e308"],
         "config role_cone_radius: expected a cone size of at most 1e+09"),
        (["handcoded", "--gui"], "--gui: expected a display"),
        (["ind.sexpr"], "an s-expression, not a controller module; convert it first: "
                        "convert ind.sexpr -o ind.py"),
        # a directory: a gp evolve run not finished, a coevolution run, one of no run
        (["RUN"], "controller RUN: a run directory flies its champion.py or best.py, and it has "
                  "neither (a run writes them when it finishes)"),
        (["COEVO"], "controller COEVO: a coevolution run (gp coevolve's) has no module to fly: "
                    "judge its champions with gp compare COEVO --opponent handcoded-guard "
                    "--config guard, or fly both with convert COEVO/champion.sexpr -o "
                    "COEVO/champion.py, then simulate COEVO --map guard --set roles=12,8"),
        (["COEVO/raiders"], "controller COEVO/raiders: expected a controller module (.py), a "
                            "run directory (its champion.py, else its best.py) or one of "
                            "handcoded, handcoded-unit, handcoded-recon, handcoded-unit-recon, "
                            "handcoded-guard; got a directory with no run in it (no "
                            "params.toml, champion.py or best.py)"),
        (["NOTES"], "expected a controller module (.py), a run directory (its champion.py, else "
                    "its best.py) or one of handcoded, handcoded-unit, handcoded-recon, "
                    "handcoded-unit-recon, handcoded-guard; not a .py file"),
        ([controller_path("exits")], "called sys.exit(0); a controller must return, not exit"),
        ([controller_path("exits_on_import")], "loading the module called sys.exit('bye')"),
        ([controller_path("ragged")], "returned row 1 [1.0, 1.0], expected 3 numbers"),
        ([controller_path("returns_text")], "returned an array of <U4, expected numbers"),
        ([controller_path("returns_none")], "returned NoneType, expected an array of shape"),
        (["handcoded", "--set", "beta=1e308"], "fitness inf, C"),
        (["handcoded", "--map", "FARAWAY"], "field 'targets[0]': expected coordinates within"),
        (["handcoded", "--out", "FILE/x.json"], "x.json: Not a directory"),
        (["handcoded", "--out", "/sys/x.json"], "cannot write /sys/x.json: Permission denied"),
        (["handcoded", "--out", "/dev/full"], "cannot write /dev/full: expected a regular file"),
        (["handcoded", "--render", "FILE/x.png"], "x.png: Not a directory"),
        # a target only a crash can reach, and coordinates past the contact's precision
        (["handcoded", "--map", "BURIED"], "target 1 at [0.0, -10.0, 0.0] lies 7 inside the"),
        (["handcoded", "--map", "INBALL"], "target 2 at [9.0, 0.0, 0.0] lies 5.5 inside sphere 1"),
        (["handcoded", "--map", "FAR"], "field 'start': expected coordinates within ±1e+09"),
    ],
)  # fmt: skip
def test_errors_are_one_line_and_exit_1(args, message, monkeypatch, tmp_path):
    monkeypatch.delenv("DISPLAY", raising=False)
    (tmp_path / "RUN").mkdir()
    (tmp_path / "RUN" / "params.toml").write_text("population = 4\n")
    for side in ("raiders", "guards"):  # as gp coevolve leaves its run
        (tmp_path / "COEVO" / side).mkdir(parents=True)
    (tmp_path / "COEVO" / "params.toml").write_text('map = "guard"\nroles = [12, 8]\n')
    (tmp_path / "COEVO" / "champion.sexpr").write_text("Tree 0:\n unitVector\n")
    (tmp_path / "NOTES").write_text("not a module")
    (tmp_path / "FILE").write_text("a file, not a directory")
    (tmp_path / "FARAWAY").write_text("time = 10\nstart = [0, 0, 0]\ntargets = [[1e308, 0, 0]]\n")
    (tmp_path / "BURIED").write_text(  # 2 below the ground's top is within reach: 7 is not
        "time = 10\nstart = [0, 0, 0]\ntargets = [[0, -10, 0]]\n"
        "ground = { min = [-100, -20, -100], max = [100, -3, 100] }\n"
    )
    (tmp_path / "INBALL").write_text(
        "time = 10\nstart = [0, 0, 0]\ntargets = [[3, 0, 0], [9, 0, 0]]\n"
        "[[spheres]]\ncenter = [9, 0, 0]\nradius = 5.5\n"
    )
    (tmp_path / "FAR").write_text("time = 10\nstart = [1e20, 0, 0]\ntargets = [[9, 0, 0]]\n")
    monkeypatch.chdir(tmp_path)
    result = run(*args, "--time", "1")
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("Error: ") and message in result.stderr
    assert len(result.stderr.splitlines()) == 1
    assert "Traceback" not in result.output
    assert result.stdout == ""


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--time", "0.01"], "time 0.01 at dt 0.05 is 0 steps: expected a simulation of 1 to"),
        (["--dt", "1000"], "time 160 at dt 1000 is 0 steps"),
        (["--map", "TINY"], "time 1e-300 at dt 0.05 is 0 steps"),
        (["--map", "ENDLESS"], "time 1e+300 at dt 0.05 is 2e+301 steps"),
        (["--vehicles", "100000"], "more than the"),
        (["--set", "contact_substeps=1000000000"], "contact tests each: expected at most"),
        # 10⁸ integration steps in each of 3,200 steps hung: refused as contact tests are
        (
            ["--set", "dynamics=point-mass", "--set", "physics_substeps=100000000"],
            "3,200 steps of 100,000,000 integration steps each: expected at most 1,000,000,000 "
            "integration steps in all (lower physics_substeps)",
        ),
        (
            ["--set", "dynamics=point-mass", "--set", f"physics_substeps={2**70}"],
            "integration steps each: expected at most",
        ),
        (["--trials", str(10**18)], "may need"),
        (["--vehicles", "1000", "--trace", "t.npz", "--time", "1e5"], "with pictures or a trace"),
        # one step of 3.0001 is not a flight of 2 (it flew one while reporting time 2)
        (["--time", "2", "--dt", "3.0001"], "expected a whole number of control steps, got 0.666"),
        (["--time", "10", "--dt", "0.3"], "time 10 at dt 0.3: expected a whole number"),
        # two outputs on one path, or a file named otherwise than its format
        (["--out", "same.png", "--render", "same.png"], "--out and --render both name same.png"),
        (["--render", "r.png", "--animate", "./r.png"], "expected a file name ending in .gif"),
        (["--animate", "a.png"], "--animate a.png: expected a file name ending in .gif"),
        (["--trace", "t.txt"], "--trace t.txt: expected a file name ending in .npz or .csv"),
        (["--render", "r.txt"], "--render r.txt: expected a file name ending in .png"),
        # a parameter given twice: neither may win silently
        (["--set", "vehicles=8", "--vehicles", "4"], "--set vehicles=8 and --vehicles 4: expected"),
        (["--set", "time=5", "--time", "3"], "--set time=5.0 and --time 3.0: expected time once"),
        (["--set", "dt=0.1", "--dt", "0.1"], "expected dt once, got both"),
    ],
)
@pytest.mark.parametrize("describe", [False, True])
def test_flights_of_no_step_or_beyond_the_machine_are_refused_before_flying(
    args, message, describe, tmp_path, monkeypatch
):
    (tmp_path / "TINY").write_text("time = 1e-300\nstart = [0, 0, 0]\ntargets = [[9, 0, 0]]\n")
    (tmp_path / "ENDLESS").write_text("time = 1e300\nstart = [0, 0, 0]\ntargets = [[9, 0, 0]]\n")
    monkeypatch.chdir(tmp_path)
    result = run(*(["--describe"] if describe else ["handcoded"]), *args)
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("Error: ") and message in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ENDLESS", "TINY"]  # no trace


def test_the_kinematic_model_ignores_physics_substeps():
    result = run("handcoded", "--time", "1", "--set", "physics_substeps=100000000")
    assert result.exit_code == 0, result.output  # it integrates nothing: not refused, no wait


def test_a_negative_seed_is_a_usage_error():
    result = run("handcoded", "--seed", "-1")
    assert result.exit_code == 2 and "Invalid value for '--seed'" in result.stderr


@pytest.mark.parametrize(
    ("modules", "flown", "note"),
    [
        ({"best.py": "keep_velocity"}, "best.py", None),
        # the champion, the run's result since issue 33, as gp compare flies it
        ({"best.py": "keep_velocity", "champion.py": "dive"}, "champion.py",
         "simulate flies the champion of the run RUN (its best of run: give RUN/best.py)"),
        ({"champion.py": "dive"}, "champion.py", "simulate flies the champion of the run RUN"),
        # a multirun's best.py is its champion when its runs are judged by champions
        ({"best.py": "dive", "champion.py": "dive"}, "champion.py",
         "simulate flies the champion of the run RUN"),
    ],
)  # fmt: skip
def test_a_run_directory_flies_its_champion_else_its_best(
    tmp_path, monkeypatch, modules, flown, note
):
    (tmp_path / "RUN").mkdir()
    for name, controller in modules.items():
        (tmp_path / "RUN" / name).write_text(Path(controller_path(controller)).read_text())
    monkeypatch.chdir(tmp_path)
    by_dir = run("RUN", "--time", "1", "--json")
    by_file = run(f"RUN/{flown}", "--time", "1", "--json")
    assert by_dir.exit_code == 0, by_dir.output
    assert json.loads(by_dir.stdout)["trials"] == json.loads(by_file.stdout)["trials"]
    told = [line for line in by_dir.stderr.splitlines() if "flies the" in line]
    assert told == ([note] if note else [])
    assert "flies the" not in by_file.stderr  # a module named: nothing to say


def test_rows_of_numbers_are_velocities_too():
    result = run(controller_path("returns_rows"), "--time", "1", "--json")
    assert result.exit_code == 0, result.output


def test_a_controllers_prints_go_to_stderr_not_into_the_json():
    result = run(controller_path("prints"), "--time", "0.5", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["controller"] == controller_path("prints")
    assert "loading: a print at import" in result.stderr
    assert "flying: a print without a newline" in result.stderr


def test_version():
    result = run("--version")
    assert result.exit_code == 0 and "version" in result.stdout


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


def test_help_names_every_shipped_controller_whole_and_the_champion_of_a_run():
    words = run("--help").stdout.replace(",", " ").split()
    assert all(name in words for name in SHIPPED)  # none broken at a hyphen
    assert "champion.py" in words


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_pictures_and_trace(tmp_path):
    png, gif, trace = tmp_path / "a.png", tmp_path / "a.gif", tmp_path / "t.npz"
    args = ["handcoded", "--time", "1", "--vehicles", "5", "--trials", "2"]
    result = run(*args, "--render", str(png), "--animate", str(gif), "--trace", str(trace))
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines() == [f"wrote {trace}", f"wrote {png}", f"wrote {gif}"]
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


@pytest.mark.parametrize(
    ("option", "name"), [("--out", "file.json"), ("--render", "file.png"), ("--trace", "f.npz")]
)
def test_unwritable_output_is_an_error_not_a_traceback(tmp_path, option, name):
    target = tmp_path / "no-such-dir" / name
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
    assert obj["config"]["time"] == time  # the time flown, not null for "the map's"
    assert obj["config"]["zeta"] == "eq15"  # every parameter of the model, its readings too
    assert obj["map"]["path_length"] > 0 and "trials" not in obj


def test_describe_refuses_an_unknown_map():
    result = run("--describe", "--map", "atlantis")
    assert result.exit_code == 1 and "map 'atlantis'" in result.output


@pytest.mark.parametrize(("compiled", "told"), [(False, True), (True, False)])
def test_a_first_flight_says_the_kernels_are_being_compiled(monkeypatch, compiled, told):
    # wherever stderr goes (a log, a capture), not only at a terminal
    monkeypatch.setattr("simulator.kernels.compiled_before", lambda *names: compiled)
    result = run("handcoded", "--time", "1")
    assert result.exit_code == 0, result.output
    notice = "simulate: compiling the simulator's kernels, once: about a minute, then cached"
    assert (notice in result.stderr) is told
    ended = re.search(r"simulate: kernels compiled, and flown, in \d+ s", result.stderr)
    assert bool(ended) is told


def test_describe_says_whether_the_kernels_are_compiled(monkeypatch):
    monkeypatch.setattr("simulator.kernels.compiled_before", lambda *names: False)
    assert json.loads(run("--describe").stdout)["kernels_compiled"] is False


def test_gui_flies_one_trial():
    result = run("handcoded", "--gui", "--trials", "2")
    assert result.exit_code == 1
    assert "--gui flies one trial live in pybullet's window: expected --trials 1, got 2" in (
        result.stderr
    )


def test_gui_with_a_display_nobody_answers_says_so(monkeypatch):
    monkeypatch.setenv("DISPLAY", ":987")  # no X server of that number here
    result = run("handcoded", "--gui")
    assert result.exit_code == 1
    assert (
        "--gui: cannot open the display ':987': expected an X server there, but none answers; "
        "try --render" in result.stderr
    )


@pytest.mark.parametrize(
    ("cached", "compiled", "stepwise"),
    [((), False, False), (("flight.fly_program",), True, False),
     (("step.fly_step", "step.sense_step"), False, True),
     (("flight.fly_program", "step.fly_step", "step.sense_step"), True, True)],
)  # fmt: skip
def test_a_flight_is_compiled_before_when_its_own_kernels_are_cached(
    monkeypatch, tmp_path, cached, compiled, stepwise
):
    from simulator import kernels

    for name in cached:  # numba's index files, as it names them
        (tmp_path / f"{name}-12.py311.nbi").write_text("index")
    monkeypatch.setattr(kernels, "CACHE", tmp_path)
    assert kernels.compiled_before(kernels.COMPILED_FLIGHT) is compiled
    assert kernels.compiled_before(kernels.STEPWISE_FLIGHT) is stepwise
    assert kernels.compiled_before() is (compiled and stepwise)
