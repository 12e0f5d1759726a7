"""Two controllers composed into one module of two teams, and the teams of a comparison
against an opponent resolved, or refused with a reason."""

import importlib.util
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from gp.errors import GPError
from gp.experiments.controllers import keep_controllers
from gp.experiments.teams import (
    Team,
    judged_against,
    resolve_against,
    team_count,
    team_numbers,
    write_teams,
)
from simulator.controllers import handcoded_guard

TWO_TREES = "Tree 0:\n(vAdd getTargetPosition unitVector)\nTree 1:\ngetClosestEnemy\n"
# a module of two roles whose answer says which module and which role gave it
ROLES_MODULE = """ROLES = 2
TERMINALS = ('getTargetPosition', '{terminal}')
def control(s, role):
    return s.getTargetPosition * ({base} + role)
"""


def load(path: Path):
    spec = importlib.util.spec_from_file_location(f"_test_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def senses(n: int = 3) -> SimpleNamespace:
    rng = np.random.default_rng(7)
    names = ("getTargetPosition", "myCurVelocity", "getClosestEnemy", "avoidVector")
    return SimpleNamespace(**{name: rng.normal(size=(n, 3)) for name in names})


@pytest.fixture
def two_modules(tmp_path):
    (tmp_path / "evolved.py").write_text(ROLES_MODULE.format(base=10, terminal="noise"))
    (tmp_path / "other.py").write_text(ROLES_MODULE.format(base=20, terminal="avoidVector"))
    return tmp_path


@pytest.mark.parametrize(
    ("team", "scales", "terminals"),
    [
        (0, (10, 21), ("getTargetPosition", "noise", "avoidVector")),  # evolved raiders
        (1, (20, 11), ("getTargetPosition", "avoidVector", "noise")),  # evolved guards
    ],
)
def test_each_role_flies_its_own_team_s_controller_as_that_role(
    two_modules, team, scales, terminals
):
    module = two_modules / "composed.py"
    write_teams(module, judged_against(team, "evolved.py", "other.py"), "a test")
    composed, s = load(module), senses()
    assert composed.ROLES == 2 and composed.SEXPR == ""
    assert terminals == composed.TERMINALS  # role 0's first, each once
    for role, scale in enumerate(scales):
        assert np.array_equal(composed.control(s, role), s.getTargetPosition * scale)
    assert module.read_text().startswith('"""a test\n')


@pytest.mark.parametrize("team", [0, 1])
def test_a_shipped_opponent_flies_the_shipped_module_s_own_role(two_modules, team):
    module = two_modules / "composed.py"
    write_teams(module, judged_against(team, "evolved.py", "handcoded-guard"), "x")
    composed, s = load(module), senses()
    other = 1 - team
    assert np.array_equal(composed.control(s, other), handcoded_guard.control(s, other))
    assert np.array_equal(composed.control(s, team), s.getTargetPosition * (10 + team))
    assert set(handcoded_guard.TERMINALS) <= set(composed.TERMINALS)


def test_the_composed_module_flies_from_wherever_it_is_moved_with_its_teams(two_modules):
    write_teams(two_modules / "composed.py", judged_against(0, "evolved.py", "other.py"), "x")
    moved = two_modules / "moved"
    moved.mkdir()
    for name in ("composed.py", "evolved.py", "other.py"):
        (moved / name).write_bytes((two_modules / name).read_bytes())
    (two_modules / "evolved.py").write_text("raise RuntimeError('the old place')\n")
    s = senses()
    assert np.array_equal(load(moved / "composed.py").control(s, 0), s.getTargetPosition * 10)


@pytest.mark.parametrize(
    ("teams", "message"),
    [
        ((Team("a/b.py", 0), Team("handcoded-guard", 1)), "expected a module file's name"),
        ((Team("b.py", 0), Team("handcoded-gaurd", 1)), "expected one of handcoded, "),
    ],
)
def test_a_composition_of_unknown_teams_is_refused(tmp_path, teams, message):
    with pytest.raises(GPError, match=message):
        write_teams(tmp_path / "m.py", teams, "x")
    assert not (tmp_path / "m.py").exists()


@pytest.mark.parametrize(
    ("name", "text", "count"),
    [
        ("handcoded-guard", None, 2),
        ("handcoded", None, 1),
        ("one.sexpr", "(vAdd getTargetPosition unitVector)\n", 1),
        ("two.sexpr", TWO_TREES, 2),
        ("bad.sexpr", "Tree 1:\nx\n", None),  # no Tree 0: convert will say
        ("roles.py", "ROLES = 2\n", 2),
        ("plain.py", "def control(s):\n    return s.myCurVelocity\n", 1),
        ("computed.py", "ROLES = len('ab')\n", None),
        ("flag.py", "ROLES = True\n", None),
        ("broken.py", "ROLES = (\n", None),
        ("missing.py", None, None),
    ],
)
def test_the_teams_of_a_controller_are_read_without_running_it(tmp_path, name, text, count):
    path = tmp_path / name
    if text is not None:
        path.write_text(text)
    spec = name if text is None and not name.endswith(".py") else str(path)
    assert team_count(spec, path) == count


@pytest.mark.parametrize(
    ("names", "numbers"),
    [((), (0, 1)), (("both",), (0, 1)), (("guards",), (1,)), (("guards", "raiders"), (0, 1))],
)
def test_team_names_are_roles_in_the_teams_order(names, numbers):
    assert team_numbers(names) == numbers


def test_an_unknown_team_is_refused():
    with pytest.raises(GPError, match="--team: expected raiders, guards or both, got 'red'"):
        team_numbers(("red",))


def coevolution_run(path: Path, roles: str = "[10, 10]") -> Path:
    for side in ("raiders", "guards"):
        (path / side).mkdir(parents=True)
    (path / "params.toml").write_text(f"roles = {roles}\n")
    (path / "champion.sexpr").write_text(TWO_TREES)
    return path


def test_each_asked_team_is_a_row_against_the_opponent_and_the_opponent_its_own(tmp_path):
    run = coevolution_run(tmp_path / "coevo-1")
    work = tmp_path / "work"
    rows = resolve_against((str(run),), (), "handcoded-guard", (0, 1), work, {}, {})
    assert [r.label for r in rows] == ["coevo-1-raiders", "coevo-1-guards", "handcoded-guard"]
    assert [r.roles for r in rows] == [(10, 10)] * 3  # the opponent flies the run's teams
    assert [r.from_run for r in rows] == ["champion", "champion", ""]
    assert rows[2].path == "handcoded-guard" and rows[2].parts == ()
    assert rows[0].parts == rows[1].parts == (str(work / "coevo-1.py"),)
    assert "vAdd" in (work / "coevo-1.py").read_text()  # converted by the real convert
    assert rows[1].path == str(work / "coevo-1-guards.py")
    assert (
        "(('simulator.controllers.handcoded_guard', 0), ('coevo-1.py', 1))"
        in Path(rows[1].path).read_text()
    )


def test_an_opponent_module_is_kept_beside_the_rows_that_fly_it(tmp_path):
    run = coevolution_run(tmp_path / "coevo-1")
    (tmp_path / "opp.py").write_text("ROLES = 2\nTERMINALS = ()\n")
    work = tmp_path / "work"
    rows = resolve_against(
        (str(run),), ("mine",), str(tmp_path / "opp.py"), (1,), work, {"mine": 1.5}, {}
    )
    assert [r.label for r in rows] == ["mine-guards", "opp"]
    assert rows[0].parts == (str(work / "mine.py"), str(work / "opp.py"))
    assert rows[0].max_speed == 1.5 and rows[1].max_speed is None
    assert "(('opp.py', 0), ('mine.py', 1))" in Path(rows[0].path).read_text()


@pytest.mark.parametrize(
    ("make", "spec", "opponent", "message"),
    [
        ({}, "run", "handcoded",
         "--opponent handcoded: expected a controller of the guard mission's 2 teams "
         r"\(ROLES = 2, or two trees: raiders, guards\), got 1 role$"),
        ({"opp.py": "ROLES = 3\n"}, "run", "opp.py", "--opponent opp.py: .*, got 3 roles$"),
        ({"opp.py": "ROLES = int('2')\n"}, "run", "opp.py", "got roles it cannot tell$"),
        ({"evolved/params.toml": "", "evolved/best.sexpr": "unitVector\n"}, "evolved",
         "handcoded-guard",
         r"controller evolved: a team is judged from a coevolution run directory \(gp "
         r"coevolve's: params.toml, raiders/, guards/ and champion.sexpr\); got a run of one "
         r"swarm \(gp evolve's\)"),
        ({"loose/x.sexpr": TWO_TREES}, "loose", "handcoded-guard",
         "got a directory without params.toml"),
        ({"one.sexpr": "unitVector\n"}, "one.sexpr", "handcoded-guard",
         "controller one.sexpr: expected a controller of the guard mission's 2 teams"),
        ({}, "run", "nowhere.py", "controller nowhere.py: no such file or directory"),
        ({"run-raiders.py": "ROLES = 2\n"}, "run", "run-raiders.py",
         r"labels must differ from the opponent's \(run-raiders\), got run-raiders, "
         "run-guards of run; give --label"),
        ({"x/run.py": "ROLES = 2\n"}, "run", "x/run.py",
         r"labels must differ from the opponent's \(run\)"),
    ],
)  # fmt: skip
def test_teams_that_cannot_be_judged_are_refused(
    tmp_path, monkeypatch, make, spec, opponent, message
):
    coevolution_run(tmp_path / "run")
    for name, text in make.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(GPError, match=message):
        resolve_against((spec,), (), opponent, (0, 1), tmp_path / "work", {}, {})


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_runs_of_other_teams_need_roles_for_the_opponent_s_own_row(tmp_path):
    runs = (coevolution_run(tmp_path / "a"), coevolution_run(tmp_path / "b", "[5, 15]"))
    specs = tuple(map(str, runs))
    with pytest.raises(GPError, match=r"the same teams \(roles\).*a: 10/10, .*b: 5/15"):
        resolve_against(specs, (), "handcoded-guard", (0,), tmp_path / "w", {}, {})
    given = {"handcoded-guard": (10, 10)}
    rows = resolve_against(specs, (), "handcoded-guard", (0,), tmp_path / "w", {}, given)
    assert [r.roles for r in rows] == [(10, 10), (5, 15), (10, 10)]


def test_kept_rows_fly_from_the_output_with_the_modules_they_load(tmp_path, two_modules):
    run = coevolution_run(tmp_path / "coevo-1")
    staged = resolve_against(
        (str(run),), (), str(two_modules / "other.py"), (0,), tmp_path / "staging", {}, {}
    )
    kept = keep_controllers(staged, tmp_path / "out")
    assert {Path(p).name for p in kept[0].parts} == {"coevo-1.py", "other.py"}
    assert all(Path(p).parent == tmp_path / "out" for r in kept for p in (r.path, *r.parts))
    for path in (tmp_path / "staging").iterdir():
        path.unlink()  # the staging directory is gone when the comparison flies
    composed, s = load(Path(kept[0].path)), senses()
    assert np.array_equal(composed.control(s, 1), s.getTargetPosition * 21)  # other's guards
