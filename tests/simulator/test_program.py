"""A controller's PROGRAM on the compiled register machine: the same bits as control(s),
for the Appendix D program and hypothesis-generated trees up to depth 17 (zero rows, NaN
and infinities included), and whole trials identical to the step-by-step flight."""

import types
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from converter import Node, convert_text, render_module
from primitives import TERMINALS
from simulator import SimConfig, load_controller, load_map, run_trials
from simulator.errors import SimulationError
from simulator.kernels.program import run_program
from simulator.program import program_of, slots
from tests.converter.test_differential import grown_trees, spine_trees, swarm_sensors

APPENDIX_D = Path(__file__).parents[2] / "examples" / "appendix-d.sexpr"


def module_of(source: str) -> types.ModuleType:
    module = types.ModuleType("controller_under_test")
    exec(compile(source, "<controller>", "exec"), module.__dict__)
    return module


def machine(module: types.ModuleType, sensors: SimpleNamespace) -> np.ndarray:
    """The module's PROGRAM run on the sensors as the simulator lays them out."""
    program = program_of(module, "test")
    assert program is not None
    rows = len(sensors.unitVector)
    table = slots(program.registers)
    values = np.full((max(table.values()) + 1, rows, 3), np.nan)  # unwritten slots: NaN
    for name, slot in table.items():
        if name in TERMINALS:
            values[slot] = getattr(sensors, name)
    masks = np.ones((1, rows), bool)
    run_program(program.ops, program.dest, program.operands, program.line_role, values, masks)
    return values[program.results[0]]


def same_bits(got: np.ndarray, expected: np.ndarray) -> None:
    np.testing.assert_array_equal(got, expected)  # NaN where NaN
    finite = np.isfinite(expected)
    assert (np.signbit(got[finite]) == np.signbit(expected[finite])).all()  # zeros' signs


@settings(max_examples=200, deadline=None)
@given(root=st.one_of(grown_trees(), spine_trees()), sensors=swarm_sensors(awkward=True))
def test_the_machine_gives_control_s_bits(root, sensors):
    module = module_of(render_module(root))
    with np.errstate(all="ignore"):
        expected = module.control(sensors)
    same_bits(machine(module, sensors), expected)


@settings(max_examples=50, deadline=None)
@given(sensors=swarm_sensors(awkward=True))
def test_appendix_d_on_the_machine(sensors):
    module = module_of(convert_text(APPENDIX_D.read_text()))
    assert len(module.PROGRAM) == 23
    with np.errstate(all="ignore"):
        expected = module.control(sensors)
    same_bits(machine(module, sensors), expected)


@settings(max_examples=20, deadline=None)
@given(sensors=swarm_sensors(awkward=True))
def test_a_lone_terminal_program_returns_that_terminal(sensors):
    module = module_of(render_module(Node("getTargetPosition")))
    assert module.PROGRAM == () and module.RESULT == "getTargetPosition"
    same_bits(machine(module, sensors), sensors.getTargetPosition)


@pytest.mark.parametrize("program", ["appendix-d", "seek and avoid"])
def test_whole_trials_fly_the_same_compiled_or_step_by_step(program, tmp_path):
    path = tmp_path / "c.py"
    if program == "appendix-d":
        path.write_text(convert_text(APPENDIX_D.read_text()))
    else:
        seek = Node("normalize", (Node("myClosestNeighbor"),))
        path.write_text(render_module(Node("vSub", (Node("getTargetPosition"), seek))))
    ctl, world, config = load_controller(path), load_map("map2"), SimConfig(time=20.0)
    compiled = run_trials(ctl, world, config, 7, 3)
    stepwise = run_trials(ctl, world, config, 7, 3, watcher=lambda step, state: None)
    assert compiled == stepwise
    assert sum(r.crashes for r in compiled) > 0 or sum(r.targets_reached for r in compiled) > 0


# issue 21: each shipped mission, compiled or step by step (recon senses the nearest unseen)
@pytest.mark.parametrize(
    "world", ["tracking-circle", "tracking-figure8", "recon-square", "shifting-goals"]
)
def test_each_mission_flies_the_same_compiled_or_step_by_step(world, tmp_path):
    goal = "getNearestUnseen" if world == "recon-square" else "getTargetPosition"
    avoid = Node("vSub", (Node("myCurVelocity"), Node("myClosestNeighbor")))
    path = tmp_path / "c.py"
    path.write_text(render_module(Node("vAdd", (Node(goal), avoid))))
    ctl, config = load_controller(path), SimConfig(time=110.0, dt=0.1)
    compiled = run_trials(ctl, load_map(world), config, 5, 2)
    stepwise = run_trials(ctl, load_map(world), config, 5, 2, watcher=lambda step, state: None)
    assert compiled == stepwise
    assert all(r.fuel > 0 for r in compiled)


BAD = [
    ("PROGRAM = 5\nRESULT = 0", "expected a tuple of rows, got int"),
    ("PROGRAM = (('vAdd', 0),)\nRESULT = 0", "expected (function, register, operands...)"),
    ("PROGRAM = (('vAdd', 0, 'unitVector'),)\nRESULT = 0", "takes 2 operands, got 1"),
    ("PROGRAM = (('vPow', 0, 'unitVector', 'unitVector'),)\nRESULT = 0", "got 'vPow'"),
    ("PROGRAM = (('vAdd', -1, 'unitVector', 'unitVector'),)\nRESULT = 0", "expected a register"),
    ("PROGRAM = (('vAdd', 0, 1, 'unitVector'),)\nRESULT = 0", "written by an earlier row"),
    ("PROGRAM = (('vAdd', 0, 'unitVector', 'getWeather'),)\nRESULT = 0", "got 'getWeather'"),
    (
        "PROGRAM = (('normalize', 0, 'unitVector', 'unitVector'),)\nRESULT = 0",
        "takes 1 operand, got 2",
    ),
    ("PROGRAM = (('vAdd', 0, 'unitVector', 'unitVector'),)\nRESULT = 3", "got 3"),
    ("PROGRAM = (('vAdd', 0, 'unitVector', 'unitVector'),)", "RESULT: expected a register"),
    (
        "TERMINALS = ('unitVector',)\nPROGRAM = (('vAdd', 0, 'unitVector', 'doubleVector'),)\n"
        "RESULT = 0",
        "expected a terminal among TERMINALS, got 'doubleVector'",
    ),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_a_malformed_program_is_refused(text, message):
    with pytest.raises(SimulationError, match=message.replace("(", r"\(").replace(")", r"\)")):
        program_of(module_of(text), "bad.py")


def test_a_module_without_a_program_flies_through_control():
    assert program_of(module_of("def control(s):\n    return s.unitVector"), "m") is None
