"""A multi-tree individual (ECJ's `Tree 0:`, `Tree 1:`, …) converts to one module of roles:
control(s, role) runs tree `role`, with the bits of that tree's own module."""

import types

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from converter import convert_text, render_module
from converter.cli import main
from converter.errors import ConvertError
from converter.tree import as_tree
from primitives.individual import individual_text
from tests.converter.test_differential import grown_trees, swarm_sensors


def module_of(source: str) -> types.ModuleType:
    module = types.ModuleType("roles_under_test")
    exec(compile(source, "<controller>", "exec"), module.__dict__)
    return module


def same_bits(got: np.ndarray, expected: np.ndarray) -> None:
    np.testing.assert_array_equal(got, expected)
    finite = np.isfinite(expected)
    assert (np.signbit(got[finite]) == np.signbit(expected[finite])).all()


@settings(max_examples=60, deadline=None)
@given(roots=st.lists(grown_trees(max_nodes=40), min_size=2, max_size=3), sensors=swarm_sensors())
def test_each_role_runs_its_own_tree(roots, sensors):
    module = module_of(convert_text(individual_text([as_tree(r) for r in roots])))
    assert module.ROLES == len(roots) == len(module.PROGRAMS) == len(module.SEXPRS)
    for role, root in enumerate(roots):
        alone = module_of(render_module(root))
        assert module.PROGRAMS[role] == (alone.PROGRAM, alone.RESULT)
        assert module.SEXPRS[role] == alone.SEXPR
        assert set(alone.TERMINALS) <= set(module.TERMINALS)
        with np.errstate(all="ignore"):
            same_bits(module.control(sensors, role), alone.control(sensors))


def test_a_role_out_of_range_is_an_error_of_the_module():
    module = module_of(convert_text("Tree 0:\nunitVector\nTree 1:\ndoubleVector\n"))
    with pytest.raises(ValueError, match="role: expected 0 … 1, got 2"):
        module.control(types.SimpleNamespace(), 2)


@pytest.mark.parametrize("text", ["(vAdd unitVector doubleVector)", "unitVector"])
def test_one_tree_under_its_header_converts_as_the_bare_expression(text):
    assert convert_text(f"Evaluated: T\nTree 0:\n{text}\n") == convert_text(text)
    assert "ROLES" not in convert_text(text)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("Tree 0:\nunitVector\nTree 1:\n(vAdd unitVector)\n", "<s>:4:17: Tree 1: vAdd takes 2"),
        ("Tree 0:\nunitVector\nTree 1:\n", "<s>:3:8: Tree 1: expected '(' or a terminal name"),
        ("Tree 0:\n(vAdd x y)\nTree 1:\nunitVector", "<s>:2:7: Tree 0: expected '(' or a term"),
        ("Tree 1:\nunitVector\n", "<s>:1:1: expected tree headers Tree 0:, Tree 1:, … in order"),
    ],
)
def test_a_bad_tree_is_named_and_placed(text, message):
    with pytest.raises(ConvertError) as caught:
        convert_text(text, "<s>")
    assert str(caught.value).startswith(message)


def test_the_command_converts_a_multi_tree_file(tmp_path):
    path = tmp_path / "ind.txt"
    path.write_text("Tree 0:\n(normalize getAvgVelocity)\nTree 1:\ngetTargetPosition\n")
    result = CliRunner().invoke(main, [str(path)])
    assert result.exit_code == 0, result.output
    assert "def control(s, role):" in result.stdout and "ROLES = 2" in result.stdout
    bad = CliRunner().invoke(main, ["-"], input="Tree 0:\nx\nTree 2:\ny\n")
    assert bad.exit_code == 1 and "got Tree 0:, Tree 2:" in bad.output
