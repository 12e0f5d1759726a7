"""Program trees as nested tuples: s-expressions both ways, depth and size, at any depth."""

import pytest
from hypothesis import given, settings

from converter import parse as convert_parse
from converter.tree import as_tree
from primitives.trees import depth, parse, size, to_sexpr
from tests.converter.test_differential import grown_trees, spine_trees


@settings(max_examples=150, deadline=None)
@given(grown_trees())
def test_the_converter_s_trees_and_these_agree_both_ways(root):
    tree = as_tree(root)
    text = to_sexpr(tree)
    assert parse(text) == tree == as_tree(convert_parse(text))
    assert parse(f"(({text}))") == tree  # redundant parentheses


@settings(max_examples=50, deadline=None)
@given(spine_trees())
def test_depth_and_size_count_nodes(root):
    def nodes(node):  # plain recursion: these trees are at most 17 deep
        return 1 + sum(nodes(a) for a in node.args)

    def levels(node):
        return 1 + max((levels(a) for a in node.args), default=0)

    tree = as_tree(root)
    assert (size(tree), depth(tree)) == (nodes(root), levels(root))


def test_a_chain_ten_thousand_deep_is_no_limit():
    text = "(vAdd unitVector " * 10_000 + "doubleVector" + ")" * 10_000
    tree = parse(text)
    assert (depth(tree), size(tree)) == (10_001, 20_001)
    assert to_sexpr(tree) == text


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "found the end"),
        ("(vAdd unitVector)", "vAdd takes 2 arguments, got 1"),
        ("(vAdd unitVector doubleVector", "expected ')'"),
        ("(vAdd unitVector doubleVector unitVector)", "expected ')', got more"),
        ("unitVector doubleVector", "expected the end"),
        ("(banana unitVector)", "expected a function name"),
        ("(vAdd unitVector vSub)", "expected a terminal"),
        (")", "found ')'"),
    ],
)
def test_bad_s_expressions_say_what_was_expected(text, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse(text)
