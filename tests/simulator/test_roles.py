"""A swarm of roles: a controller of several programs (a multi-tree individual's module),
each flown by the vehicles of its role, compiled as step by step and to the same bits."""

import re
import types

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from converter import convert_text
from converter.tree import as_tree
from primitives import TERMINALS
from primitives.individual import individual_text
from simulator import SimConfig, load_controller, load_map, run_trials
from simulator.errors import SimulationError
from simulator.kernels.program import run_program
from simulator.program import program_of, slots
from tests.converter.test_differential import grown_trees, swarm_sensors

SEEK = "(vSub getTargetPosition (normalize myClosestNeighbor))"
FLOCK = "(vAdd (vAdd getCloserVector getAwayVector) (vMult getAvgVelocity doubleVector))"


def module_of(source: str) -> types.ModuleType:
    module = types.ModuleType("roles_under_test")
    exec(compile(source, "<controller>", "exec"), module.__dict__)
    return module


def write(tmp_path, name: str, *sexprs: str):
    path = tmp_path / f"{name}.py"
    text = (
        "\n".join(f"Tree {i}:\n{s}" for i, s in enumerate(sexprs)) if len(sexprs) > 1 else sexprs[0]
    )
    path.write_text(convert_text(text))
    return load_controller(path)


@settings(max_examples=60, deadline=None)
@given(
    roots=st.lists(grown_trees(max_nodes=40), min_size=2, max_size=3),
    sensors=swarm_sensors(awkward=True),
    data=st.data(),
)
def test_the_machine_runs_each_row_s_own_program(roots, sensors, data):
    module = module_of(convert_text(individual_text([as_tree(r) for r in roots])))
    program = program_of(module, "test")
    rows = len(sensors.unitVector)
    row_role = np.array(
        data.draw(st.lists(st.integers(0, len(roots) - 1), min_size=rows, max_size=rows))
    )
    table = slots(program.registers)
    values = np.full((max(table.values()) + 1, rows, 3), np.nan)
    for name, slot in table.items():
        if name in TERMINALS:
            values[slot] = getattr(sensors, name)
    masks = np.stack([row_role == k for k in range(len(roots))])
    run_program(program.ops, program.dest, program.operands, program.line_role, values, masks)
    for role in range(len(roots)):
        with np.errstate(all="ignore"):
            expected = module.control(sensors, role)[row_role == role]
        got = values[program.results[role]][row_role == role]
        np.testing.assert_array_equal(got, expected)


def test_whole_trials_of_roles_fly_the_same_compiled_or_step_by_step(tmp_path):
    ctl = write(tmp_path, "two", SEEK, FLOCK)
    world, config = load_map("map2"), SimConfig(time=20.0, roles=(15, 5))
    compiled = run_trials(ctl, world, config, 7, 3)
    stepwise = run_trials(ctl, world, config, 7, 3, watcher=lambda step, state: None)
    assert compiled == stepwise
    swapped = run_trials(write(tmp_path, "swapped", FLOCK, SEEK), world, config, 7, 3)
    assert swapped != compiled  # the roles fly different programs


@pytest.mark.parametrize("watched", [False, True])
def test_one_program_for_every_role_flies_as_the_one_tree_controller(tmp_path, watched):
    world, config = load_map("baseline"), SimConfig(time=15.0)
    watcher = (lambda step, state: None) if watched else None
    alone = run_trials(write(tmp_path, "one", FLOCK), world, config, 3, 2, watcher)
    twice = write(tmp_path, "twice", FLOCK, FLOCK)
    assert run_trials(twice, world, config.replace(roles=(12, 8)), 3, 2, watcher) == alone


def test_a_python_module_of_roles_flies_through_control(tmp_path):
    path = tmp_path / "by_hand.py"
    path.write_text(
        "ROLES = 2\nTERMINALS = ('getTargetPosition',)\n"
        "def control(s, role):\n    return s.getTargetPosition * (1.0 if role == 0 else -1.0)\n"
    )
    ctl = load_controller(path)
    assert ctl.roles == 2
    config = SimConfig(time=5.0, vehicles=4, roles=(2, 2))
    results = run_trials(ctl, load_map("baseline"), config, 0, 1)
    assert results[0].center_dist > 0


@pytest.mark.parametrize(
    ("sexprs", "roles", "message"),
    [
        (
            (SEEK, FLOCK),
            (),
            "expected a swarm of 2 roles (one per program), got no roles (set roles",
        ),
        (
            (SEEK, FLOCK),
            (10, 5, 5),
            "expected a swarm of 2 roles (one per program), got roles = 10, 5, 5",
        ),
        (
            (SEEK, FLOCK, SEEK),
            (15, 5),
            "expected a swarm of 3 roles (one per program), got roles = 15, 5 (2 roles)",
        ),
    ],
)
def test_a_swarm_of_other_roles_than_the_controller_s_is_refused(tmp_path, sexprs, roles, message):
    ctl = write(tmp_path, "c", *sexprs)
    with pytest.raises(SimulationError, match=re.escape(message)):
        run_trials(ctl, load_map("baseline"), SimConfig(time=1.0, roles=roles), 0, 1)


def test_a_controller_of_one_program_flies_every_role(tmp_path):
    ctl, world = write(tmp_path, "one", SEEK), load_map("baseline")
    plain = run_trials(ctl, world, SimConfig(time=5.0), 0, 2)
    assert run_trials(ctl, world, SimConfig(time=5.0, roles=(15, 5)), 0, 2) == plain


ROWS = "(('vAdd', 0, 'unitVector', 'doubleVector'),)"
BAD = [
    ("PROGRAMS = 5", "PROGRAMS: expected a tuple of (rows, result) pairs, one per role, got 5"),
    ("PROGRAMS = ()", "PROGRAMS: expected a tuple of (rows, result) pairs"),
    (f"PROGRAMS = (({ROWS}, 0), ({ROWS},))", "got ((("),
    (f"PROGRAMS = (({ROWS}, 0), (7, 0))", "PROGRAMS[1]: expected a tuple of rows, got int"),
    (f"PROGRAMS = (({ROWS}, 0), ((), 0))", "PROGRAMS[1]: result: expected a register written"),
    (
        f"PROGRAMS = (({ROWS}, 0), ((('normalize', 1, 0),), 1))",
        "PROGRAMS[1] row 0 (normalize): expected a register written by an earlier row",
    ),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_malformed_programs_of_roles_are_refused(text, message):
    with pytest.raises(SimulationError, match=re.escape(message)):
        program_of(module_of(text), "bad.py")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("ROLES = 0", "ROLES: expected a number of roles 1 … 64, got 0"),
        ("ROLES = '2'", "ROLES: expected a number of roles 1 … 64, got '2'"),
        (
            f"ROLES = 3\nPROGRAMS = (({ROWS}, 0), ({ROWS}, 0))",
            "expected one program per role (3), got 2",
        ),
        (f"PROGRAMS = (({ROWS}, 0), ({ROWS}, 0))", "expected one program per role (1), got 2"),
    ],
)
def test_a_bad_count_of_roles_is_refused_on_loading(tmp_path, text, message):
    path = tmp_path / "bad.py"
    path.write_text(text + "\ndef control(s, role=0):\n    return s.unitVector\n")
    with pytest.raises(SimulationError, match=re.escape(message)):
        load_controller(path)


# --- vehicles of different kinds by role

KINDS = SimConfig(time=20.0, roles=(15, 5), role_max_speed=(2.0, 1.2))


def test_a_role_flies_at_its_own_maximum_speed():
    from simulator.render import Trace

    trace = Trace()
    run_trials(load_controller("handcoded-unit"), load_map("baseline"), KINDS, 3, 1, trace)
    speed = np.linalg.norm(trace.arrays()["velocity"][:, 0], axis=-1)  # (records, vehicles)
    assert speed[:, 15:].max() <= 1.2 + 1e-12 < speed[:, :15].max()


def test_a_role_senses_within_its_own_radius(tmp_path):
    """A role blind beyond 0.01 sees nobody, the other role with the model's sensor does:
    the same hand-made module of two roles, asked for its neighbours' mean velocity."""
    path = tmp_path / "count.py"
    path.write_text(
        "import numpy as np\nROLES = 2\nTERMINALS = ('getAvgVelocity', 'getTargetPosition')\n"
        "SEEN = []\n"
        "def control(s, role):\n"
        "    SEEN.append((role, np.abs(s.getAvgVelocity).sum(axis=1) > 0))\n"
        "    return s.getTargetPosition\n"
    )
    ctl = load_controller(path)
    config = SimConfig(time=0.05, roles=(15, 5), role_sensor_radius=(8.0, 0.01))
    run_trials(ctl, load_map("baseline"), config, 0, 1)
    (_, seen), _ = ctl.module.SEEN  # role 0's call, then role 1's: the same senses
    assert seen[:15].any() and not seen[15:].any()


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        # roles not set: say so, not "0 roles"
        (
            {"role_max_speed": (2.0, 1.0)},
            "config role_max_speed: one value per role: expected roles set too (e.g. "
            "roles=15,5), got 2.0, 1.0 and no roles",
        ),
        (
            {"roles": (15, 5), "role_max_speed": (2.0, 1.0, 1.0)},
            "expected one value per role (2 roles), got 3",
        ),
        (
            {"roles": (15, 5), "role_max_speed": (2.0, 0.5)},
            "role_max_speed: expected at least min_speed 1.0, got 0.5",
        ),
        (
            {"roles": (15, 5), "role_sensor_radius": (8.0, 0.0)},
            "role_sensor_radius: expected positive numbers, one per role",
        ),
        (
            {"roles": (15, 5), "role_sensor_radius": (8.0, float("inf"))},
            "role_sensor_radius: expected positive",
        ),
    ],
)
def test_bad_kinds_of_vehicles_are_refused(changes, message):
    with pytest.raises(SimulationError, match=re.escape(message)):
        SimConfig(**changes)


def test_the_kinds_default_to_the_model_s_vehicle():
    config = SimConfig(roles=(15, 5), role_max_speed=(2.0, 1.0))
    assert config.vehicle_values("max_speed").tolist() == [2.0] * 15 + [1.0] * 5
    assert config.vehicle_values("sensor_radius").tolist() == [8.0] * 20
    assert "role_sensor_radius" not in config.to_dict()


# --- getClosestOtherRole

OTHER = "(vAdd getTargetPosition (vMult getClosestOtherRole doubleVector))"


def test_a_tree_sensing_another_role_flies_the_same_compiled_or_step_by_step(tmp_path):
    ctl = write(tmp_path, "two", OTHER, SEEK)
    config = SimConfig(time=20.0, roles=(15, 5), sensor_noise=0.05)
    compiled = run_trials(ctl, load_map("baseline"), config, 4, 2)
    stepwise = run_trials(ctl, load_map("baseline"), config, 4, 2, lambda step, state: None)
    assert compiled == stepwise
    alone = run_trials(write(tmp_path, "seek", SEEK), load_map("baseline"), config, 4, 2)
    assert compiled != alone  # the sense did something


def test_sensing_another_role_without_roles_is_refused(tmp_path):
    ctl = write(tmp_path, "one", OTHER)
    with pytest.raises(SimulationError, match=re.escape(
        "senses getClosestOtherRole, which only a swarm of roles gives: expected roles"
    )):  # fmt: skip
        run_trials(ctl, load_map("baseline"), SimConfig(time=1.0), 0, 1)


def test_a_role_of_larger_cones_touches_more():
    ctl, world = load_controller("handcoded-unit"), load_map("baseline")
    plain = SimConfig(time=20.0, roles=(10, 10))
    larger = plain.replace(role_cone_radius=(0.1, 0.6), role_cone_height=(0.8, 2.4))
    crashes = [
        sum(r.crashes_vehicle for r in run_trials(ctl, world, c, 0, 4)) for c in (plain, larger)
    ]
    assert crashes[1] > crashes[0]
    with pytest.raises(
        SimulationError,
        match=re.escape("role_cone_height: expected one value per role (2 roles), got 1"),
    ):
        plain.replace(role_cone_height=(0.8,))
