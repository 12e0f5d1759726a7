"""The compiled vector functions give bit for bit the numpy reference's values."""

import numpy as np
import pytest
from numba.core.errors import TypingError

from primitives import compiled, vector, vector_numpy

NAMES = ["vMult", "vDiv", "vCross", "normalize"]


def awkward_rows(rng: np.random.Generator, n: int) -> np.ndarray:
    """Ordinary rows mixed with zero, tiny, huge and non-finite ones."""
    rows = rng.normal(scale=10.0, size=(n, 3))
    specials = [0.0, 1e-13, 1e-12, 1e200, np.inf, -np.inf, np.nan]
    for i in range(0, n, 3):
        rows[i, rng.integers(3)] = specials[rng.integers(len(specials))]
    rows[1] = 0.0
    return rows


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("seed", range(5))
def test_compiled_equals_reference(name, seed):
    rng = np.random.default_rng(seed)
    a, b = awkward_rows(rng, 40), awkward_rows(rng, 40)
    args = (a,) if name == "normalize" else (a, b)
    with np.errstate(all="ignore"):
        expected = getattr(vector_numpy, name)(*args)
    np.testing.assert_array_equal(getattr(compiled, name)(*args), expected)


def test_the_served_functions_are_the_compiled_ones():
    assert vector.vDiv is compiled.vDiv and vector.vAdd is vector_numpy.vAdd


@pytest.mark.parametrize("name", ["vMult", "vDiv", "vCross"])
@pytest.mark.parametrize("shapes", [((4, 3), (3, 3)), ((4, 3), (4, 2)), ((4, 2), (4, 2))])
def test_mismatched_shapes_are_refused(name, shapes):
    a, b = (np.ones(s) for s in shapes)
    with pytest.raises(ValueError, match=r"same \(n, 3\) shape"):
        getattr(compiled, name)(a, b)


def test_arrays_of_other_dimensions_do_not_compile():
    with pytest.raises(TypingError):
        compiled.vDiv(np.ones(3), np.ones(3))


def test_integer_input_gives_float_output():
    a = np.array([[3, 0, 4]])
    np.testing.assert_array_equal(compiled.vDiv(a, a), [[0.6, 0.0, 0.8]])


def test_views_and_fortran_order_work():
    base = np.asfortranarray(np.arange(18.0).reshape(6, 3))
    np.testing.assert_array_equal(
        compiled.vMult(base[::2], base[1::2]), vector_numpy.vMult(base[::2], base[1::2])
    )
