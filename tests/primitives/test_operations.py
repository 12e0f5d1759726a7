"""The compiled forms derived from the row forms give bit for bit the numpy reference's values."""

import numpy as np
import pytest
from numba.core.errors import TypingError

from primitives import FUNCTIONS, functions, operations, vector
from primitives.functions import FORMS

NAMES = [f.name for f in FORMS if f.array == "compiled"]
compiled = operations._GENERATED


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
    args = tuple(awkward_rows(rng, 40) for _ in range(FUNCTIONS[name].arity))
    with np.errstate(all="ignore"):
        expected = getattr(functions, name)(*args)
    got = getattr(compiled, name)(*args)
    np.testing.assert_array_equal(got, expected)
    assert (np.signbit(got) == np.signbit(expected)).all()  # the last bit: zeros' signs too


@pytest.mark.parametrize("name", [f.name for f in FORMS])
@pytest.mark.parametrize("seed", range(3))
def test_the_register_machine_s_rows_equal_the_reference(name, seed):
    rng = np.random.default_rng(seed)
    rows = [awkward_rows(rng, 40) for _ in range(4)]
    with np.errstate(all="ignore"):
        expected = getattr(functions, name)(*rows[: FUNCTIONS[name].arity])
    code = operations.CODES[name]
    values = np.stack([*rows, np.full((40, 3), np.nan)])  # slots 0-3 the operands, 4 the result
    operations.apply_line(code, values, 4, 0, 1, 2, 3, np.ones(40, bool))
    got = values[4]
    np.testing.assert_array_equal(got, expected)
    assert (np.signbit(got) == np.signbit(expected)).all()


def test_an_unknown_code_writes_nothing():
    values = np.ones((2, 5, 3))
    operations.apply_line(len(FORMS), values, 1, 0, 0, 0, 0, np.ones(5, bool))
    np.testing.assert_array_equal(values[1], 1.0)  # an unknown function writes nothing


def test_the_served_functions_are_the_array_forms():
    assert vector.vDiv is compiled.vDiv and vector.vAdd is functions.vAdd
    assert FUNCTIONS["vDiv"].fn is vector.vDiv


def test_the_generated_module_is_written_from_the_declarations(tmp_path):
    text = operations.source()
    assert "do not edit" in text and all(f"def {n}(" in text for n in NAMES)
    assert text.count("if code ==") == len(FORMS)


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
        compiled.vMult(base[::2], base[1::2]), functions.vMult(base[::2], base[1::2])
    )
