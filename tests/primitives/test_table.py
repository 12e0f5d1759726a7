"""The declared primitive set and the thesis's named sets."""

import pytest

from primitives import FUNCTIONS, PRIMITIVES, TERMINALS, PrimitiveSet, primitive_set


def test_every_function_has_an_implementation_and_every_terminal_none():
    assert all(p.fn is not None and p.arity > 0 for p in FUNCTIONS.values())
    assert all(p.fn is None and p.is_terminal for p in TERMINALS.values())
    assert set(PRIMITIVES) == set(FUNCTIONS) | set(TERMINALS)


@pytest.mark.parametrize(
    ("name", "n_functions", "n_terminals", "absent"),
    [
        ("T0", 4, 8, "myCurPosition"),
        ("T1", 4, 7, "getAvgVelocity"),
        ("test1", 5, 9, "normalize"),
        ("conditional", 5, 8, "normalize"),
        ("all", 7, 12, None),
    ],
)
def test_named_sets(name, n_functions, n_terminals, absent):
    s = primitive_set(name)
    assert (len(s.functions), len(s.terminals)) == (n_functions, n_terminals)
    assert absent not in s.functions + s.terminals


def test_unknown_set_names_the_known_ones():
    with pytest.raises(ValueError, match="expected one of: T0, T1"):
        primitive_set("T9")


@pytest.mark.parametrize(("functions", "terminals"), [(("vAdd",), ("vSub",)), (("nope",), ())])
def test_a_set_must_name_real_primitives(functions, terminals):
    with pytest.raises(ValueError, match="is not a"):
        PrimitiveSet("bad", functions, terminals)
