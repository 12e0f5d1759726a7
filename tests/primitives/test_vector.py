"""The vector functions against hand computations, row by row."""

import numpy as np
import pytest

from primitives import FUNCTIONS
from primitives.vector import normalize, vAdd, vCross, vDiv, vMult, vSub

A = np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [-1.0, 0.5, 2.0]])
B = np.array([[3.0, 0.0, 4.0], [1.0, 1.0, 1.0], [0.0, 0.0, 0.0]])


@pytest.mark.parametrize(
    ("fn", "expected"),
    [
        (vAdd, [[4, 2, 7], [1, 1, 1], [-1, 0.5, 2]]),
        (vSub, [[-2, 2, -1], [-1, -1, -1], [-1, 0.5, 2]]),
        (vMult, [[5, 10, 15], [0, 0, 0], [0, 0, 0]]),
        # |b| = 5 in row 0; row 2 divides by a zero vector: protected, a unchanged.
        (vDiv, [[0.2, 0.4, 0.6], [0, 0, 0], [-1, 0.5, 2]]),
        (vCross, [[8, 5, -6], [0, 0, 0], [0, 0, 0]]),
    ],
)
def test_binary_functions_row_by_row(fn, expected):
    np.testing.assert_allclose(fn(A, B), np.array(expected, dtype=float))


def test_normalize_gives_unit_rows_and_zero_for_zero():
    out = normalize(A)
    np.testing.assert_allclose(np.linalg.norm(out[[0, 2]], axis=1), [1.0, 1.0])
    np.testing.assert_allclose(out[0], A[0] / np.sqrt(14.0))
    np.testing.assert_array_equal(out[1], [0.0, 0.0, 0.0])


def test_protection_threshold_is_tiny_not_zero():
    tiny = np.full((1, 3), 1e-14)
    np.testing.assert_array_equal(vDiv(A[:1], tiny), A[:1])
    np.testing.assert_array_equal(normalize(tiny), np.zeros((1, 3)))


def test_protected_functions_raise_no_warning_on_zero_vectors():
    zero = np.zeros((4, 3))
    with np.errstate(all="raise"):
        vDiv(zero, zero)
        normalize(zero)


def test_table_functions_are_the_vector_functions():
    assert FUNCTIONS["vDiv"].fn is vDiv
    assert FUNCTIONS["normalize"].arity == 1
