"""Differential test: compiled modules agree with a plain recursive evaluation of the tree."""

from types import SimpleNamespace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from converter import Node, render_module, to_sexpr
from converter.tree import depth
from primitives import CONSTANTS, FUNCTIONS, TERMINALS

MAX_DEPTH = 17  # docs/model.md §9: the deepest tree GP may breed
FUNCTION_NAMES = sorted(FUNCTIONS)
TERMINAL_NAMES = sorted(TERMINALS)


def evaluate(node: Node, sensors: SimpleNamespace) -> np.ndarray:
    """The tree's value, straight from the definitions: no registers, no generated code."""
    if node.is_terminal:
        return getattr(sensors, node.name)
    return FUNCTIONS[node.name].fn(*(evaluate(arg, sensors) for arg in node.args))


@st.composite
def grown_trees(draw, max_depth: int = MAX_DEPTH, max_nodes: int = 120) -> Node:
    """Random trees over every primitive, at most max_depth deep and about max_nodes big."""
    budget = [max_nodes]

    def grow(level: int) -> Node:
        budget[0] -= 1
        if level == max_depth or budget[0] <= 0 or draw(st.integers(0, 2)) == 0:
            return Node(draw(st.sampled_from(TERMINAL_NAMES)))
        name = draw(st.sampled_from(FUNCTION_NAMES))
        return Node(name, tuple(grow(level + 1) for _ in range(FUNCTIONS[name].arity)))

    return grow(1)


@st.composite
def spine_trees(draw) -> Node:
    """Trees exactly as deep as drawn (up to 17): one path down, small trees beside it."""
    node = Node(draw(st.sampled_from(TERMINAL_NAMES)))
    for level in range(draw(st.integers(1, MAX_DEPTH)) - 1, 0, -1):
        name = draw(st.sampled_from(FUNCTION_NAMES))
        arity = FUNCTIONS[name].arity
        args = [draw(grown_trees(max_depth=min(3, MAX_DEPTH - level))) for _ in range(arity)]
        args[draw(st.integers(0, arity - 1))] = node
        node = Node(name, tuple(args))
    return node


@st.composite
def swarm_sensors(draw, awkward: bool = False) -> SimpleNamespace:
    """Random (n, 3) sensor arrays in which some rows are zero, as for an empty neighbourhood;
    ``awkward``: huge values too, and NaN, infinities and subnormals among the entries."""
    n = draw(st.integers(1, 6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    scales = [1e-13, 1.0, 50.0, 1e200] if awkward else [1e-13, 1.0, 50.0]
    arrays = {}
    for name in TERMINAL_NAMES:
        values = rng.normal(scale=draw(st.sampled_from(scales)), size=(n, 3))
        values[rng.random(n) < 0.3] = 0.0
        if awkward:
            special = rng.random((n, 3)) < 0.1
            values[special] = rng.choice([np.nan, np.inf, -np.inf, 1e-300], special.sum())
        arrays[name] = np.tile(CONSTANTS[name], (n, 1)) if name in CONSTANTS else values
    return SimpleNamespace(**arrays)


def compile_control(root: Node):
    namespace: dict = {}
    exec(compile(render_module(root), "<controller>", "exec"), namespace)
    return namespace


@settings(max_examples=200, deadline=None)
@given(root=st.one_of(grown_trees(), spine_trees()), sensors=swarm_sensors())
def test_compiled_control_equals_recursive_evaluation(root, sensors):
    assert depth(root) <= MAX_DEPTH
    before = {name: array.copy() for name, array in vars(sensors).items()}
    module = compile_control(root)
    with np.errstate(all="ignore"):
        expected = evaluate(root, sensors)
    got = module["control"](sensors)
    assert got.shape == expected.shape == (len(sensors.unitVector), 3)
    np.testing.assert_allclose(got, expected, rtol=1e-12, equal_nan=True)
    for name, array in before.items():  # the controller must not change what it is given
        np.testing.assert_array_equal(getattr(sensors, name), array)
    assert module["SEXPR"] == to_sexpr(root)


def test_the_zero_rows_take_the_protected_branches():
    # An independent check that the protected cases are exercised and agree: vDiv by a zero
    # row returns the numerator, normalize of a zero row is zero.
    zero_and_one = np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 4.0]])
    sensors = SimpleNamespace(getAvgVelocity=zero_and_one, unitVector=np.ones((2, 3)))
    root = Node("vAdd", (Node("normalize", (Node("getAvgVelocity"),)),
                         Node("vDiv", (Node("unitVector"), Node("getAvgVelocity")))))  # fmt: skip
    got = compile_control(root)["control"](sensors)
    np.testing.assert_allclose(got, [[1.0, 1.0, 1.0], [0.6 + 0.2, 0.2, 0.8 + 0.2]])
