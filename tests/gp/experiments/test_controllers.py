"""Controllers resolved from every kind of source, and refused with a reason."""

from pathlib import Path

import pytest

from gp.errors import GPError
from gp.experiments.controllers import (
    flown_lines,
    resolve_controllers,
    roles_by_controller,
    speeds_by_controller,
)


def test_controllers_resolve_from_every_kind_of_source(tmp_path):
    run = tmp_path / "run7"
    run.mkdir()
    (run / "best.sexpr").write_text("(vAdd getTargetPosition unitVector)\n")
    (tmp_path / "walk.sexpr").write_text("getTargetPosition\n")
    (tmp_path / "mod.py").write_text("SEXPR = 'x'\n")
    done = tmp_path / "run8"  # a finished run: its best.py is taken over its best.sexpr
    done.mkdir()
    (done / "best.py").write_text("SEXPR = 'best'\n")
    (done / "best.sexpr").write_text("unitVector\n")
    specs = ("handcoded", str(run), str(tmp_path / "walk.sexpr"), str(tmp_path / "mod.py"))
    work = tmp_path / "work"
    controllers = resolve_controllers((*specs, str(done)), (), work, {"handcoded": 1.0})
    assert [c.label for c in controllers] == ["handcoded", "run7", "walk", "mod", "run8"]
    assert [c.max_speed for c in controllers] == [1.0, None, None, None, None]
    assert controllers[0].path == "handcoded"
    assert "vAdd" in Path(controllers[1].path).read_text()  # converted by the real convert
    assert Path(controllers[3].path).read_text() == "SEXPR = 'x'\n"  # copied as is
    assert Path(controllers[4].path) == work / "run8.py"
    assert Path(controllers[4].path).read_text() == "SEXPR = 'best'\n"


@pytest.mark.parametrize(
    ("files", "specs", "labels", "message"),
    [
        ({}, ("missing.sexpr",), (), "missing.sexpr: no such file"),
        ({"bad.sexpr": "(vAdd unitVector"}, ("bad.sexpr",), (), "bad.sexpr: convert failed"),
        (
            {"run/x": ""},
            ("run",),
            (),
            "needs champion.py, champion.sexpr, best.py or best.sexpr; it has none of them",
        ),
        ({"a/b.py": "", "c/b.py": ""}, ("a/b.py", "c/b.py"), (), "labels must differ"),
        ({"b.py": ""}, ("b.py",), ("x", "y"), "one label for each of the 1 controllers"),
        ({"b.py": "", "c.py": ""}, ("b.py", "c.py"), ("x",), r"\(or none\), got 1"),
        ({"b.py": ""}, ("b.py",), ("a/b",), "plain name"),
    ],
)
def test_bad_controllers_are_refused(tmp_path, monkeypatch, files, specs, labels, message):
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(GPError, match=message):
        resolve_controllers(specs, labels, tmp_path / "work", {})


SHIPPED_SPEEDS = {"handcoded": 1.0, "handcoded-unit": 1.0}  # as thesis.toml gives them


@pytest.mark.parametrize(
    ("labels", "options", "expected"),
    [
        (["handcoded", "x"], {}, {"handcoded": 1.0}),
        (["hc", "x"], {}, {"hc": 1.0}),  # issue 9: relabelled, it flies at 1.0 still
        (["hc", "x"], {"hc": 1.5}, {"hc": 1.5}),  # an option may use the label
        (["hc", "x"], {"x.py": 0.5}, {"hc": 1.0, "x": 0.5}),
    ],
)
def test_a_maximum_speed_is_the_file_s_by_name_then_the_options(labels, options, expected):
    specs = ("handcoded", "x.py")
    assert speeds_by_controller(specs, labels, SHIPPED_SPEEDS, options) == expected


def test_one_controller_may_fly_at_two_speeds_under_two_labels():
    specs, labels = ("handcoded", "handcoded", "x.py"), ["slow", "fast", "x"]
    got = speeds_by_controller(specs, labels, SHIPPED_SPEEDS, {"fast": 2.0})
    assert got == {"slow": 1.0, "fast": 2.0}
    got = speeds_by_controller(specs, labels, {}, {"handcoded": 1.5, "slow": 1.0})
    assert got == {"slow": 1.0, "fast": 1.5}


@pytest.mark.parametrize(
    ("from_file", "options", "message"),
    [
        ({"bogus": 1.0}, {}, "\\[max_speed\\]: 'bogus' names no controller of this comparison"),
        ({}, {"bogus": 1.0}, "--max-speed bogus=1: 'bogus' names no controller"),
        ({}, {"handcoded-unit": 1.0}, "'handcoded-unit' names no controller"),
    ],
)
def test_a_maximum_speed_for_no_controller_is_refused(from_file, options, message):
    with pytest.raises(GPError, match=message):
        speeds_by_controller(("handcoded", "x.py"), ["hc", "x"], from_file, options)


# --- issue 22: controllers of several trees fly a swarm of roles

TWO = "Tree 0:\ngetTargetPosition\nTree 1:\n(vAdd getTargetPosition unitVector)\n"


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_roles_come_from_the_option_or_the_run_directory(tmp_path):
    (tmp_path / "two.sexpr").write_text(TWO)
    run = tmp_path / "run"
    run.mkdir()
    (run / "best.sexpr").write_text(TWO)
    (run / "params.toml").write_text("trees = 2\nroles = [12, 8]\n")
    specs = (str(tmp_path / "two.sexpr"), str(run), "handcoded")
    labels = ["two", "run", "handcoded"]
    options = roles_by_controller(specs, labels, {"two": (15, 5)})
    controllers = resolve_controllers(specs, (), tmp_path / "work", {}, options)
    assert [c.roles for c in controllers] == [(15, 5), (12, 8), ()]
    assert [c.settings for c in controllers] == [("roles=15,5",), ("roles=12,8",), ()]
    again = resolve_controllers(specs, (), tmp_path / "w2", {}, {**options, str(run): (10, 10)})
    assert again[1].roles == (10, 10)  # the option over the run's own


@pytest.mark.parametrize(
    ("text", "roles", "message"),
    [
        (TWO, (), "2 trees, flown by a swarm of roles: expected --roles .*=N,N,... with 2 "
         "vehicle counts \\(one per tree\\), got none"),
        (TWO, (10, 5, 5), "with 2 vehicle counts \\(one per tree\\), got --roles 10,5,5"),
    ],
)  # fmt: skip
def test_roles_that_do_not_fit_the_trees_are_refused(tmp_path, text, roles, message):
    (tmp_path / "c.sexpr").write_text(text)
    spec = str(tmp_path / "c.sexpr")
    with pytest.raises(GPError, match=message):
        resolve_controllers((spec,), (), tmp_path / "work", {}, {spec: roles} if roles else {})


def test_roles_for_no_controller_are_refused():
    with pytest.raises(GPError, match="--roles x=15,5: 'x' names no controller"):
        roles_by_controller(("handcoded",), ["handcoded"], {"x": (15, 5)})


# --- issue 33: a run directory flies its champion when it has one

CHAMPION_PY, BEST_PY = "SEXPR = 'champion'\n", "SEXPR = 'best'\n"


@pytest.mark.parametrize(
    ("files", "spec", "from_run", "flown"),
    [
        ({"champion.py": CHAMPION_PY, "champion.sexpr": "unitVector\n", "best.py": BEST_PY},
         "run", "champion", CHAMPION_PY),
        ({"champion.sexpr": "(vAdd unitVector unitVector)\n", "best.py": BEST_PY}, "run",
         "champion", "vAdd"),  # converted by the real convert
        ({"best.py": BEST_PY, "best.sexpr": "unitVector\n"}, "run", "best of run", BEST_PY),
        ({"best.sexpr": "(vAdd getTargetPosition unitVector)\n"}, "run", "best of run",
         "getTargetPosition"),  # a run made before champions
        ({"champion.py": CHAMPION_PY, "best.py": BEST_PY, "params.toml": ""}, "run/best.py",
         "best of run", BEST_PY),  # the best of run asked for by name
        ({"champion.py": CHAMPION_PY, "params.toml": ""}, "run/champion.py", "champion",
         CHAMPION_PY),
        ({"champion.py": CHAMPION_PY, "best.py": BEST_PY}, "run/best.py", "", BEST_PY),
    ],
)  # fmt: skip
def test_a_run_directory_flies_its_champion_else_its_best_of_run(
    tmp_path, monkeypatch, files, spec, from_run, flown
):
    (tmp_path / "run").mkdir()
    for name, text in files.items():
        (tmp_path / "run" / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    (controller,) = resolve_controllers((spec,), ("c",), tmp_path / "work", {})
    assert controller.from_run == from_run
    assert Path(controller.path) == tmp_path / "work" / "c.py"
    assert flown in Path(controller.path).read_text()


def test_the_command_line_says_what_each_run_directory_flies(tmp_path, monkeypatch):
    champion = BEST_PY + "# the champion\n"
    runs = {
        "new": {"champion.py": champion, "best.py": BEST_PY},
        "old": {"best.py": BEST_PY},
        "multi": {"champion.py": BEST_PY, "best.py": BEST_PY},  # its best is its champion
    }
    for run, files in runs.items():
        (tmp_path / run).mkdir()
        (tmp_path / run / "params.toml").write_text("")
        for name, text in files.items():
            (tmp_path / run / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    specs = ("new", "old", "new/best.py", "multi", "handcoded")
    controllers = resolve_controllers(specs, ("a", "b", "c", "m", "d"), tmp_path / "work", {})
    assert [c.from_run for c in controllers] == [
        "champion",
        "best of run",
        "best of run",
        "champion",
        "",
    ]
    assert flown_lines(controllers) == [
        "a flies the champion of the run new (its best of run: give new/best.py)",
        "b flies the best of run of the run old",
        "c flies the best of run of the run new",
        "m flies the champion of the run multi",
    ]


def test_a_run_directory_counts_the_trees_of_the_program_it_flies(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "champion.sexpr").write_text(TWO)
    (run / "best.sexpr").write_text("unitVector\n")
    with pytest.raises(GPError, match="controller .*run: 2 trees, flown by a swarm of roles"):
        resolve_controllers((str(run),), (), tmp_path / "work", {})
    (run / "params.toml").write_text("trees = 2\nroles = [12, 8]\n")
    (controller,) = resolve_controllers((str(run),), (), tmp_path / "work", {})
    assert (controller.roles, controller.from_run) == ((12, 8), "champion")


def test_a_run_s_program_named_as_a_file_brings_the_run_s_roles(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "best.py").write_text(BEST_PY)
    (run / "params.toml").write_text("trees = 2\nroles = [12, 8]\n")
    (tmp_path / "other.py").write_text(BEST_PY)
    specs = (str(run / "best.py"), str(tmp_path / "other.py"))
    controllers = resolve_controllers(specs, ("best", "other"), tmp_path / "work", {})
    assert [c.roles for c in controllers] == [(12, 8), ()]
