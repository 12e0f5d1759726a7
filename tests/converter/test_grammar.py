"""The grammar accepts exactly the programs over the primitive set (docs/model.md §3)."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from converter import ConvertError, parse, to_sexpr
from converter.tree import Node, depth
from primitives import PRIMITIVES, Primitive

ECJ_INDIVIDUAL = """Evaluated: T
Fitness: Standardized=12.5 Adjusted=0.074 Hits=3
Tree 0:
 (vAdd (vSub getTargetPosition
     myClosestNeighbor) (normalize
     unitVector))
"""


@pytest.mark.parametrize(
    ("text", "sexpr"),
    [
        ("unitVector", "unitVector"),
        ("  doubleVector\n", "doubleVector"),
        ("(unitVector)", "unitVector"),
        ("(vAdd unitVector doubleVector)", "(vAdd unitVector doubleVector)"),
        ("((vAdd unitVector doubleVector))", "(vAdd unitVector doubleVector)"),
        ("(vAdd (unitVector) ((doubleVector)))", "(vAdd unitVector doubleVector)"),
        ("(vAdd(vSub unitVector unitVector)unitVector)",
         "(vAdd (vSub unitVector unitVector) unitVector)"),
        ("(normalize\n\t  myCurVelocity\r\n)", "(normalize myCurVelocity)"),
        ("(normalize\u00a0myCurVelocity\u2003)", "(normalize myCurVelocity)"),
        ("(vCross getAwayVector (vDiv getCloserVector getAvgHeading))",
         "(vCross getAwayVector (vDiv getCloserVector getAvgHeading))"),
        ("Tree 0:\n(vMult unitVector unitVector)", "(vMult unitVector unitVector)"),
        (ECJ_INDIVIDUAL,
         "(vAdd (vSub getTargetPosition myClosestNeighbor) (normalize unitVector))"),
    ],
)  # fmt: skip
def test_good_programs_parse_to_their_normal_form(text, sexpr):
    assert to_sexpr(parse(text)) == sexpr


# (text, line, column, what the message must say); positions counted by hand.
BAD_PROGRAMS = [
    ("", 1, 1, "expected '(' or a terminal name, got end of input"),
    ("  \n\n", 1, 1, "got end of input"),
    ("foo", 1, 1, "got 'foo', which is not a primitive"),
    # what may come within the call's arity: another argument, or only ')'
    ("(vAdd unitVector", 1, 17, "expected '(' or a terminal name, got end of input"),
    ("(vAdd unitVector doubleVector", 1, 30, "expected ')', got end of input"),
    ("(vAdd (vAdd unitVector unitVector) unitVector", 1, 46, "expected ')', got end of input"),
    ("(vAdd unitVector (normalize unitVector", 1, 39, "expected ')', got end of input"),
    ("(vAdd unitVector unitVector foo)", 1, 29, "expected ')', got 'foo', which is not a"),
    ("(vAdd unitVector unitVector vSub)", 1, 29, "expected ')', got function 'vSub'"),
    ("(vAdd unitVector foo)", 1, 18, "expected '(' or a terminal name, got 'foo', which is"),
    ("(vAdd unitVector doubleVector))", 1, 31, "expected end of input, got ')'"),
    (")", 1, 1, "got ')'"),
    ("()", 1, 2, "expected '(', a function name or a terminal name, got ')'"),
    ("(vAdd unitVector doubleVector) unitVector", 1, 32, "expected end of input, got terminal"),
    ("unitVector doubleVector", 1, 12, "expected end of input, got terminal 'doubleVector'"),
    ("vAdd unitVector doubleVector", 1, 1, "got function 'vAdd'"),
    ("(vAdd unitVector)", 1, 17, "vAdd takes 2 arguments, got 1: expected another argument"),
    ("(normalize)", 1, 11, "expected '(' or a terminal name, got ')'"),
    ("(normalize unitVector doubleVector)", 1, 23, "normalize takes 1 argument, got 2"),
    ("(vSub unitVector\n  unitVector\n  (vAdd unitVector unitVector))", 3, 4, "got argument 3"),
    ("(vAdd __import__ os)", 1, 7, "got '__import__', which is not a primitive"),
    ("(os.system x)", 1, 2, "got 'os.system', which is not a primitive"),
    ("(vAdd unitVector s.unitVector)", 1, 18, "got 's.unitVector', which is not a primitive"),
    ("(vAddx unitVector unitVector)", 1, 2, "did you mean 'vAdd'?"),
    ("(vadd unitVector unitVector)", 1, 2, "did you mean 'vAdd'?"),
    ("(vAdd unitVector unitVector);", 1, 29, "got ';', which is not a primitive"),
    ("(unitVector doubleVector)", 1, 13, "expected ')', got terminal 'doubleVector'"),
    ("(vAdd unitVector\n   (vSub doubleVector))", 2, 22, "vSub takes 2 arguments, got 1"),
    ("Evaluated: T\nTree 0:\n (vAdd\n  unitVector x)", 4, 14, "got 'x', which is not"),
    ("Tree 0:\n", 1, 8, "got end of input"),
]


@pytest.mark.parametrize(("text", "line", "column", "what"), BAD_PROGRAMS)
def test_bad_programs_are_refused_with_line_column_and_reason(text, line, column, what):
    with pytest.raises(ConvertError) as caught:
        parse(text, "ind.sexpr")
    error = caught.value
    assert (error.line, error.column) == (line, column)
    assert what in error.what
    assert str(error).startswith(f"ind.sexpr:{line}:{column}: ")


@pytest.mark.parametrize("ending", ["\r\n", "\r"])
@pytest.mark.parametrize(
    "text",
    [text for text, *_ in BAD_PROGRAMS if "\n" in text]
    + ["Tree 0:\n(vAdd unitVector\n  x)\nTree 1:\nunitVector\n", "Tree 1:\nunitVector\n"],
)
def test_other_line_ends_are_refused_at_the_same_line_and_column(text, ending):
    """Lines that end in \\r\\n or \\r read as those that end in \\n: the same error, at the
    same place, with the same line shown (ECJ's form with them was refused at its header)."""
    with pytest.raises(ConvertError) as unix:
        parse(text, "ind.sexpr")
    with pytest.raises(ConvertError) as other:
        parse(text.replace("\n", ending), "ind.sexpr")
    assert str(other.value) == str(unix.value)


@pytest.mark.parametrize(
    ("text", "context"),
    [
        ("(vAdd a b)", "(vAdd a b)\n      ^"),
        ("(vAdd unitVector\n  (vSub q unitVector))", "  (vSub q unitVector))\n        ^"),
        # A tab is shown expanded, so that the caret stands under the spot.
        ("\t(vAdd zz unitVector)", " " * 8 + "(vAdd zz unitVector)\n" + " " * 14 + "^"),
        ("(vAdd\x0c unitVector\r\n bad)", " bad)\n ^"),  # \x0c is no line break for Lark
    ],
)
def test_the_message_shows_the_line_with_a_caret_under_the_spot(text, context):
    with pytest.raises(ConvertError) as caught:
        parse(text)
    assert str(caught.value).endswith("\n" + context)


def test_the_context_of_a_long_line_is_clipped_around_the_spot():
    text = "(vAdd " * 50 + "nope" + " unitVector)" * 50
    with pytest.raises(ConvertError) as caught:
        parse(text)
    row, caret = str(caught.value).splitlines()[1:]
    assert row[caret.index("^") :].startswith("nope")
    assert len(row) <= 81


def test_positions_are_recorded_on_the_nodes():
    root = parse("(vAdd\n  unitVector (normalize doubleVector))")
    assert (root.line, root.column) == (1, 2)
    assert [(a.line, a.column) for a in root.args] == [(2, 3), (2, 15)]


def test_a_primitive_added_to_the_set_is_accepted_without_a_grammar_edit():
    extended = {
        **PRIMITIVES,
        "vNeg": Primitive("vNeg", 1, "minus a"),
        "vLerp": Primitive("vLerp", 3, "a + (b - a) |c|"),
        "zeroVector": Primitive("zeroVector", 0, "the constant (0, 0, 0)"),
    }
    root = parse("(vLerp (vNeg zeroVector) unitVector zeroVector)", primitives=extended)
    assert to_sexpr(root) == "(vLerp (vNeg zeroVector) unitVector zeroVector)"
    with pytest.raises(ConvertError, match="vLerp takes 3 arguments, got 2"):
        parse("(vLerp zeroVector unitVector)", primitives=extended)
    with pytest.raises(ConvertError, match="'vNeg', which is not a primitive"):
        parse("(vNeg unitVector)")  # the shared set has no vNeg


def test_every_declared_primitive_is_accepted():
    for name, primitive in PRIMITIVES.items():
        text = f"({name}{' unitVector' * primitive.arity})" if primitive.arity else name
        root = parse(text)
        assert (root.name, len(root.args)) == (name, primitive.arity)


@pytest.mark.parametrize(
    "text",
    [
        "(vAdd " * 10_000 + "unitVector" + " doubleVector)" * 10_000,
        "(vSub unitVector " * 10_000 + "doubleVector" + ")" * 10_000,
        "(" * 10_000 + "unitVector" + ")" * 10_000,
    ],
    ids=["left-chain", "right-chain", "parentheses"],
)
def test_very_deep_input_parses_without_recursion(text):
    root = parse(text)
    assert depth(root) == (1 if root.is_terminal else 10_001)


def test_nodes_compare_by_structure_not_position():
    assert parse("(vAdd unitVector\n doubleVector)") == Node(
        "vAdd", (Node("unitVector"), Node("doubleVector"))
    )


WORDS = [*PRIMITIVES, "(", ")", " ", "\n", "\t", "\u00a0", "Tree 0:\n", "os.system", "é", ";", ""]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(WORDS) | st.text(max_size=3), max_size=30).map(" ".join))
def test_any_text_parses_or_is_refused_with_a_convert_error(text):
    try:
        root = parse(text)
    except ConvertError as error:
        assert error.line >= 1 and error.column >= 1
        assert str(error).count("\n") == 2  # the message, the line, the caret
    else:
        assert parse(to_sexpr(root)) == root
