"""Code generation: docs/model.md §3's register reuse, the Appendix D golden body, the module."""

import ast
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from converter import ConvertError, Node, convert_text, parse, render_module
from converter.codegen import generate

GOLDEN = Path(__file__).parent / "golden"


def load(source: str) -> dict:
    namespace: dict = {}
    exec(compile(source, "<controller>", "exec"), namespace)
    return namespace


def test_appendix_d_gives_exactly_the_thesis_body():
    code = generate(parse((GOLDEN / "appendix-d.sexpr").read_text()))
    assert list(code.lines) == (GOLDEN / "appendix-d.tvar").read_text().splitlines()
    assert code.result == "tVar0"


def test_appendix_d_module_holds_the_golden_body_inside_control():
    module = convert_text((GOLDEN / "appendix-d.sexpr").read_text())
    golden = (GOLDEN / "appendix-d.tvar").read_text().splitlines()
    control = module[module.index("def control(s):") :].splitlines()
    assert [line.strip() for line in control[3:-1]] == golden
    assert control[-1].strip() == "return tVar0"


# Registers worked out by hand from docs/model.md §3: a node in tVarR puts its j-th non-terminal
# argument (j counted from 0) in tVar(R + j); terminals are read in place.
@pytest.mark.parametrize(
    ("text", "lines"),
    [
        ("(vAdd unitVector doubleVector)", ["tVar0 = vAdd(s.unitVector, s.doubleVector)"]),
        ("((vAdd (unitVector) ((doubleVector))))", ["tVar0 = vAdd(s.unitVector, s.doubleVector)"]),
        (
            "(vAdd unitVector (normalize doubleVector))",
            ["tVar0 = normalize(s.doubleVector)", "tVar0 = vAdd(s.unitVector, tVar0)"],
        ),
        (
            "(vAdd (normalize unitVector) (vSub myCurVelocity doubleVector))",
            [
                "tVar0 = normalize(s.unitVector)",
                "tVar1 = vSub(s.myCurVelocity, s.doubleVector)",
                "tVar0 = vAdd(tVar0, tVar1)",
            ],
        ),
        (
            "(vAdd (vSub unitVector doubleVector)"
            " (vCross (vSub getAwayVector getCloserVector) (normalize getAvgHeading)))",
            [
                "tVar0 = vSub(s.unitVector, s.doubleVector)",
                "tVar1 = vSub(s.getAwayVector, s.getCloserVector)",
                "tVar2 = normalize(s.getAvgHeading)",
                "tVar1 = vCross(tVar1, tVar2)",
                "tVar0 = vAdd(tVar0, tVar1)",
            ],
        ),
        (
            "(normalize (normalize (vDiv unitVector (vMult doubleVector unitVector))))",
            [
                "tVar0 = vMult(s.doubleVector, s.unitVector)",
                "tVar0 = vDiv(s.unitVector, tVar0)",
                "tVar0 = normalize(tVar0)",
                "tVar0 = normalize(tVar0)",
            ],
        ),
    ],
)
def test_register_reuse_on_small_trees(text, lines):
    assert list(generate(parse(text)).lines) == lines


@pytest.mark.parametrize(
    ("text", "terminals", "functions"),
    [
        ("myCurVelocity", ("myCurVelocity",), ()),
        (
            "(vAdd unitVector (vSub myCurVelocity unitVector))",  # the inner line runs first
            ("myCurVelocity", "unitVector"),
            ("vAdd", "vSub"),
        ),
        (
            "(vSub (normalize getAvgHeading) (vCross getAwayVector getAvgHeading))",
            ("getAvgHeading", "getAwayVector"),
            ("normalize", "vCross", "vSub"),
        ),
    ],
)
def test_terminals_in_first_use_order_and_functions_used(text, terminals, functions):
    code = generate(parse(text))
    assert (code.terminals, code.functions) == (terminals, functions)


def test_the_module_records_the_normalised_source_and_what_it_reads():
    namespace = load(convert_text("((vAdd\n  (getTargetPosition) unitVector))"))
    assert namespace["SEXPR"] == "(vAdd getTargetPosition unitVector)"
    assert namespace["TERMINALS"] == ("getTargetPosition", "unitVector")
    assert parse(namespace["SEXPR"]) == parse("(vAdd getTargetPosition unitVector)")


def test_the_module_imports_only_numpy_and_the_shared_vector_functions():
    tree = ast.parse(convert_text((GOLDEN / "appendix-d.sexpr").read_text()))
    imports = [node for node in ast.walk(tree) if isinstance(node, ast.Import | ast.ImportFrom)]
    assert [ast.unparse(node) for node in imports] == [
        "import numpy as np",
        "from primitives.vector import vAdd, vDiv, vMult, vSub",
    ]
    assert ast.get_docstring(tree)


def test_a_lone_terminal_returns_a_copy_of_that_terminal():
    namespace = load(convert_text("getTargetPosition"))
    sensed = np.arange(6.0).reshape(2, 3)
    velocities = namespace["control"](SimpleNamespace(getTargetPosition=sensed))
    np.testing.assert_array_equal(velocities, sensed)
    assert velocities is not sensed and not np.shares_memory(velocities, sensed)
    assert namespace["TERMINALS"] == ("getTargetPosition",)


def test_control_ignores_bad_numbers_instead_of_warning():
    # pytest turns warnings into errors here, so an overflow outside np.errstate would fail.
    namespace = load(convert_text("(vMult unitVector (vMult doubleVector doubleVector))"))
    huge = np.full((1, 3), 1e300)
    velocities = namespace["control"](SimpleNamespace(unitVector=huge, doubleVector=huge))
    assert np.isinf(velocities).all()


@pytest.mark.parametrize(
    ("root", "what"),
    [
        (Node("__import__('os').system('true')"), "expected a terminal of the primitive set"),
        (Node("vAdd", (Node("unitVector"), Node("os"))), "got 'os'"),
        (Node("eval", (Node("unitVector"),)), "expected a function of the primitive set"),
        (Node("vAdd", (Node("unitVector"),)), "vAdd takes 2 arguments, got 1"),
        (Node("unitVector", (Node("unitVector"),)), "expected a function"),
    ],
)
def test_only_primitive_names_reach_the_code_even_from_hand_built_trees(root, what):
    with pytest.raises(ConvertError, match=re.escape(what)):
        render_module(root)


def test_a_10000_deep_chain_converts_and_runs():
    text = "(vAdd " * 10_000 + "unitVector" + " doubleVector)" * 10_000
    namespace = load(convert_text(text))
    velocities = namespace["control"](
        SimpleNamespace(unitVector=np.ones((2, 3)), doubleVector=np.full((2, 3), 2.0))
    )
    np.testing.assert_array_equal(velocities, np.full((2, 3), 1.0 + 2.0 * 10_000))


def _line_of(row) -> str:
    """A PROGRAM row written back as the line of control(s) it stands for."""
    name, dest, *operands = row
    args = [f"s.{a}" if isinstance(a, str) else f"tVar{a}" for a in operands]
    return f"tVar{dest} = {name}({', '.join(args)})"


@pytest.mark.parametrize(
    "text",
    [
        (GOLDEN / "appendix-d.sexpr").read_text(),
        "(vAdd (normalize getAvgHeading) (vCross unitVector (vSub myCurVelocity doubleVector)))",
        "(normalize (normalize (normalize getTargetPosition)))",
        "(ifLess getAvgVelocity (vAdd unitVector myCurVelocity) getTargetPosition"
        " (normalize getCenterNeighbors))",
    ],
)
def test_the_program_as_data_is_the_code_line_for_line(text):
    code = generate(parse(text))
    assert [_line_of(row) for row in code.program] == list(code.lines)
    namespace: dict = {}
    exec(render_module(parse(text)), namespace)
    assert namespace["PROGRAM"] == code.program and namespace["RESULT"] == 0


def test_a_lone_terminal_s_program_is_empty_and_returns_the_terminal():
    namespace: dict = {}
    exec(render_module(parse("myClosestNeighbor")), namespace)
    assert namespace["PROGRAM"] == () and namespace["RESULT"] == "myClosestNeighbor"
