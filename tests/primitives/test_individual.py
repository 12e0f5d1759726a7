"""An individual's file: one tree a bare s-expression, K trees ECJ's `Tree i:` form."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from converter.tree import as_tree
from primitives.individual import MAX_TREES, individual_text, parse_individual, tree_sections
from primitives.trees import to_sexpr
from tests.converter.test_differential import grown_trees


@settings(max_examples=60, deadline=None)
@given(st.lists(grown_trees(), min_size=1, max_size=4))
def test_the_file_gives_back_its_trees(roots):
    trees = tuple(as_tree(root) for root in roots)
    text = individual_text(trees)
    assert parse_individual(text) == trees
    assert text.endswith("\n")
    assert text.startswith("Tree 0:\n") == (len(trees) > 1)


def test_one_tree_is_the_bare_s_expression():
    tree = ("vAdd", "unitVector", "doubleVector")
    assert individual_text([tree]) == to_sexpr(tree) + "\n"


def test_ecj_s_preamble_is_no_part_of_a_tree_and_positions_are_kept():
    text = "Evaluated: T\nFitness: 3.0\nTree 0:\n unitVector\nTree 1:\n (vAdd\n  x y)\n"
    first, second = tree_sections(text)
    assert first.split() == ["unitVector"] and second.split() == ["(vAdd", "x", "y)"]
    assert len(first) == len(second) == len(text)
    assert second.splitlines()[6] == text.splitlines()[6]  # line 7 stays line 7


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("Tree 1:\nunitVector\n", "expected tree headers Tree 0:, Tree 1:, … in order, got Tree 1"),
        ("Tree 0:\nx\nTree 0:\ny\n", "got Tree 0:, Tree 0:"),
        ("Tree 0:\nx\nTree 2:\ny\n", "got Tree 0:, Tree 2:"),
        ("".join(f"Tree {i}:\nunitVector\n" for i in range(MAX_TREES + 1)), "at most 64 trees"),
        ("Tree 0:\nunitVector\nTree 1:\n", "expected a primitive or '('"),
    ],
)
def test_bad_files_are_refused_saying_what_came(text, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        parse_individual(text)
