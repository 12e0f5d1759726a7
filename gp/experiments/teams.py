"""Two controllers composed into one controller of two teams (docs/model.md §10).

A guard mission's teams are a swarm's two roles (role 0 the raiders, role 1 the guards).
To judge one team of a coevolved champion against a fixed opponent, the judged team's
role flies the champion's program for it and the other role the opponent's:
:func:`write_teams` writes that module (templates/teams.py.tmpl), which loads each
team's controller from a module file beside it, or a controller simulate ships by its
module's name, and asks it for that team's role. It is the one place the composition is
written: ``gp compare --opponent`` and examples/studies/coevolution.py use it.

Which roles a controller has is read without running it (:func:`team_count`): a shipped
controller's from SHIPPED_ROLES, an s-expression's trees, a module's literal ``ROLES``.
"""

from __future__ import annotations

import ast
import importlib.resources
from dataclasses import dataclass
from pathlib import Path
from string import Template

from gp.engine.opponents import SIDES
from gp.errors import GPError
from gp.experiments.compare import Contender
from gp.experiments.controllers import (
    SHIPPED,
    SHIPPED_ROLES,
    checked_roles,
    controller_labels,
    module_for,
    run_program,
    run_roles,
)
from gp.run.coevolve_dir import is_coevolution_run
from primitives.atomic_write import write_atomically
from primitives.individual import TreeHeaderError, tree_spans

TEAMS = SIDES  # a guard mission's teams, by role: ("raiders", "guards")
SHIPPED_PACKAGE = "simulator.controllers"


@dataclass(frozen=True)
class Team:
    """One role of a composed module: the controller that flies it and which of that
    controller's roles it flies."""

    controller: str  # a module file's name, beside the composed module, or a shipped name
    role: int


def shipped_module(name: str) -> str:
    """The dotted name of the module of a controller simulate ships.

    >>> shipped_module("handcoded-guard")
    'simulator.controllers.handcoded_guard'
    """
    if name not in SHIPPED_ROLES:
        raise GPError(f"controller {name}: expected one of {', '.join(SHIPPED_ROLES)}")
    return f"{SHIPPED_PACKAGE}.{name.replace('-', '_')}"


def judged_against(team: int, judged: str, opponent: str) -> tuple[Team, Team]:
    """The roles of ``judged``'s team ``team`` (0 raiders, 1 guards) flown against
    ``opponent``'s other team: each controller flies its own role.

    >>> judged_against(1, "champion.py", "handcoded-guard")[0]
    Team(controller='handcoded-guard', role=0)
    """
    if team not in range(len(TEAMS)):
        raise GPError(f"team {team}: expected 0 (raiders) or 1 (guards)")
    return tuple(Team(judged if r == team else opponent, r) for r in range(len(TEAMS)))  # type: ignore[return-value]


def write_teams(module: Path, teams: tuple[Team, ...], what: str) -> None:
    """Write to ``module`` (atomically) the controller whose role r flies ``teams[r]``;
    each module file a team names must lie beside ``module`` when it flies. ``what``, one
    line, heads its docstring."""
    entries = []
    for team in teams:
        name = team.controller
        if name.endswith(".py"):
            if Path(name).name != name:
                raise GPError(f"team {name}: expected a module file's name, beside {module}")
        else:
            name = shipped_module(name)
        entries.append((name, team.role))
    template = importlib.resources.files("templates").joinpath("teams.py.tmpl")
    text = Template(template.read_text(encoding="utf-8")).substitute(
        what=what.replace('"""', "'''").strip(), count=len(teams), teams=repr(tuple(entries))
    )
    write_atomically(module, text)


def team_count(spec: str, path: Path) -> int | None:
    """The roles (teams) of the controller named ``spec`` whose program is the file
    ``path`` (a shipped controller: no file), read without running it: a shipped
    controller's, an s-expression's trees, a module's ``ROLES = N`` (1 without one);
    None when it cannot be told (a module that computes ROLES, an unreadable file)."""
    if spec in SHIPPED_ROLES and not Path(spec).exists():
        return SHIPPED_ROLES[spec]
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError):
        return None
    if path.suffix != ".py":
        try:
            return len(tree_spans(text))
        except TreeHeaderError:
            return None
    return _module_roles(text)


def _module_roles(text: str) -> int | None:
    try:
        tree = ast.parse(text)
    except SyntaxError:
        return None
    values = [
        node.value
        for node in tree.body
        if isinstance(node, ast.Assign)
        and any(isinstance(t, ast.Name) and t.id == "ROLES" for t in node.targets)
    ]
    if not values:
        return 1  # the simulator's default: one program for every vehicle
    value = values[-1]
    if isinstance(value, ast.Constant) and type(value.value) is int:
        return value.value
    return None


def team_numbers(names: tuple[str, ...]) -> tuple[int, ...]:
    """``--team`` values as the teams' roles, in the teams' order: ``both`` is every team.

    >>> team_numbers(("guards",)), team_numbers(("both",)), team_numbers(())
    ((1,), (0, 1), (0, 1))
    """
    asked = set()
    for name in names:
        if name != "both" and name not in TEAMS:
            raise GPError(f"--team: expected {', '.join(TEAMS)} or both, got {name!r}")
        asked |= set(TEAMS) if name == "both" else {name}
    return tuple(r for r, team in enumerate(TEAMS) if team in asked or not names)


def resolve_against(
    specs: tuple[str, ...],
    labels: tuple[str, ...],
    opponent: str,
    teams: tuple[int, ...],
    workdir: Path,
    speeds: dict[str, float],
    roles: dict[str, tuple[int, ...]],
) -> tuple[Contender, ...]:
    """Each controller's ``teams``, each flown against ``opponent``'s other team (one
    contender per controller and team, labelled LABEL-TEAM), then ``opponent`` itself, the
    reference every row shares a team with. ``workdir`` gets each controller's module and
    each composed one; ``speeds`` keyed by label, ``roles`` by the name in ``specs`` (or
    ``opponent``). GPError for an opponent or a controller of other than two teams, or a
    run directory that is not a coevolution run's."""
    names = controller_labels(specs, labels)
    opponent_label = controller_labels((opponent,), ())[0]
    rows_named = [f"{label}-{TEAMS[team]}" for label in names for team in teams]
    if opponent_label in (*rows_named, *names):  # names: each one's module, LABEL.py
        raise GPError(
            f"controller labels must differ from the opponent's ({opponent_label}), got "
            f"{', '.join(rows_named)} of {', '.join(names)}; give --label"
        )
    opponent_path = _teams_of(opponent, "--opponent")
    workdir.mkdir(parents=True, exist_ok=True)
    flown = module_for(opponent, workdir / f"{opponent_label}.py")
    opposing = flown if flown in SHIPPED else Path(flown).name
    rows, counts = [], []
    for spec, label in zip(specs, names, strict=True):
        program, which = _teams_of(spec, "controller"), run_program(spec)[1]
        module = Path(module_for(spec, workdir / f"{label}.py"))
        counts.append(checked_roles(spec, roles.get(spec, run_roles(spec))))
        for team in teams:
            composed = workdir / f"{label}-{TEAMS[team]}.py"
            what = (f"{label}'s {TEAMS[team]} ({program}) against the "
                    f"{TEAMS[1 - team]} of {opponent}")  # fmt: skip
            write_teams(composed, judged_against(team, module.name, opposing), what)
            parts = (str(module),) + (() if flown in SHIPPED else (flown,))
            rows.append(Contender(
                f"{label}-{TEAMS[team]}", str(composed), spec, speeds.get(label), counts[-1],
                which, parts,
            ))  # fmt: skip
    own = roles.get(opponent) or _common(counts, specs)
    reference = Contender(
        opponent_label, flown, opponent, speeds.get(opponent_label),
        checked_roles(opponent, own), run_program(opponent)[1] if opponent_path else "",
    )  # fmt: skip
    return (*rows, reference)


def check_teams(specs: tuple[str, ...], opponent: str) -> None:
    """GPError unless ``opponent`` and every controller of ``specs`` fly the two teams
    (nothing converted or flown: before anything else is asked of them)."""
    _teams_of(opponent, "--opponent")
    for spec in specs:
        _teams_of(spec, "controller")


def _teams_of(spec: str, role: str) -> Path | None:
    """The program file of ``spec`` (None: a shipped controller), refused unless it flies
    the two teams: a coevolution run directory, a two-role module or s-expression."""
    what = f"{role} {spec}"
    path = Path(spec)
    if path.is_dir() and not is_coevolution_run(path):
        got = "a run of one swarm (gp evolve's)" if (path / "params.toml").is_file() else (
            "a directory without params.toml")  # fmt: skip
        raise GPError(
            f"{what}: a team is judged from a coevolution run directory (gp coevolve's: "
            f"params.toml, {', '.join(f'{t}/' for t in TEAMS)} and champion.sexpr); got {got}"
        )
    program = None if spec in SHIPPED and not path.exists() else run_program(spec)[0]
    if program is not None and not program.is_file():
        return program  # module_for says it is missing
    count = team_count(spec, program or path)
    if count != len(TEAMS):
        got = f"{count} role{'s' * (count != 1)}" if count else "roles it cannot tell"
        raise GPError(
            f"{what}: expected a controller of the guard mission's {len(TEAMS)} teams "
            f"(ROLES = 2, or two trees: {', '.join(TEAMS)}), got {got}"
        )
    return program


def _common(counts: list[tuple[int, ...]], specs: tuple[str, ...]) -> tuple[int, ...]:
    """The roles every judged controller flies, which the opponent's own row flies too."""
    if len(set(counts)) > 1:
        given = ", ".join(f"{s}: {'/'.join(map(str, c)) or 'none'}" for s, c in zip(
            specs, counts, strict=True))  # fmt: skip
        raise GPError(
            f"--opponent: expected every controller to fly the same teams (roles), so that "
            f"the opponent's own row is flown as they are; got {given} (give --roles)"
        )
    return counts[0] if counts else ()
