"""Trees: depth in nodes, size, paths, replacement, s-expressions and back."""

import re
from pathlib import Path

import pytest

from gp.engine.tree import depth, parse, paths, replace, size, subtree, to_sexpr
from gp.errors import GPError

APPENDIX_D = (Path(__file__).parents[3] / "examples" / "appendix-d.sexpr").read_text()


@pytest.mark.parametrize(
    ("text", "expected_depth", "expected_size"),
    [
        ("unitVector", 1, 1),
        ("(vAdd unitVector doubleVector)", 2, 3),
        ("(normalize (vSub getTargetPosition myCurVelocity))", 3, 4),
        ("(vAdd (vAdd (vAdd unitVector unitVector) unitVector) unitVector)", 4, 7),
    ],
)
def test_depth_counts_nodes_and_size_counts_all(text, expected_depth, expected_size):
    tree = parse(text)
    assert (depth(tree), size(tree)) == (expected_depth, expected_size)


@pytest.mark.parametrize(
    "text",
    [
        "unitVector",
        "(vAdd unitVector doubleVector)",
        "(vMult (normalize getAvgHeading) (vCross myCurPosition getAwayVector))",
        APPENDIX_D,
    ],
)
def test_printing_and_parsing_round_trip(text):
    tree = parse(text)
    assert parse(to_sexpr(tree)) == tree
    assert to_sexpr(tree) == " ".join(text.split())


@pytest.mark.parametrize(
    ("text", "same_as"),
    [
        ("((vAdd unitVector doubleVector))", "(vAdd unitVector doubleVector)"),
        ("(unitVector)", "unitVector"),
        ("(vAdd (unitVector) ((doubleVector)))", "(vAdd unitVector doubleVector)"),
    ],
)
def test_redundant_parentheses_are_legal(text, same_as):
    assert parse(text) == parse(same_as)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "found the end"),
        ("(vAdd unitVector)", "vAdd takes 2 arguments, got 1"),
        ("(vAdd unitVector doubleVector", "expected ')'"),
        ("(vAdd unitVector doubleVector unitVector)", "expected ')'"),
        ("unitVector doubleVector", "expected the end"),
        ("(banana unitVector)", "expected a function name"),
        ("(vAdd unitVector vSub)", "expected a terminal"),
        (")", "found ')'"),
    ],
)
def test_bad_s_expressions_say_what_was_expected(text, message):
    with pytest.raises(GPError, match=re.escape(message)):
        parse(text)


def test_paths_are_prefix_order_and_address_their_subtrees():
    tree = parse("(vAdd (vSub unitVector doubleVector) myCurVelocity)")
    listed = list(paths(tree))
    assert [p for p, _ in listed] == [(), (0,), (0, 0), (0, 1), (1,)]
    for path, node in listed:
        assert subtree(tree, path) == node


def test_replace_changes_only_the_addressed_subtree():
    tree = parse("(vAdd (vSub unitVector doubleVector) myCurVelocity)")
    new = replace(tree, (0, 1), parse("(normalize getTargetPosition)"))
    assert to_sexpr(new) == "(vAdd (vSub unitVector (normalize getTargetPosition)) myCurVelocity)"
    assert to_sexpr(tree) == "(vAdd (vSub unitVector doubleVector) myCurVelocity)"
    assert replace(tree, (), "unitVector") == "unitVector"
