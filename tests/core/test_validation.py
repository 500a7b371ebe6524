import numpy as np
import pytest
import scipy.sparse as sp

from fusevib.core.exceptions import DimensionError, FusevibError, ValidationError
from fusevib.core.validation import (
    as_labels,
    as_matrix,
    as_scalar,
    as_signal_array,
    as_square_operator,
    as_vector,
    index_of,
)


def test_as_matrix_promotes_scalar_and_is_readonly():
    m = as_matrix(3.0, "D")
    assert m.shape == (1, 1)
    with pytest.raises(ValueError, match="read-only"):
        m[0, 0] = 1.0


def test_as_matrix_names_argument_and_shapes():
    with pytest.raises(DimensionError, match=r"B: expected shape \(6, any\), got \(5, 2\)"):
        as_matrix(np.zeros((5, 2)), "B", shape=(6, None))
    with pytest.raises(DimensionError, match="A: expected a 2-D matrix"):
        as_matrix(np.zeros((2, 2, 2)), "A")
    with pytest.raises(ValidationError, match="C: contains NaN"):
        as_matrix([[np.nan]], "C")
    with pytest.raises(ValidationError, match="A: expected a real numeric matrix"):
        as_matrix([["a"]], "A")
    with pytest.raises(ValidationError, match="expected a dense array"):
        as_matrix(sp.eye(2), "A")


def test_exceptions_subclass_builtins():
    assert issubclass(DimensionError, ValueError)
    assert issubclass(ValidationError, FusevibError)


def test_square_operator_keeps_sparse():
    out = as_square_operator(sp.eye(3, format="coo"), "K")
    assert sp.issparse(out)
    with pytest.raises(DimensionError, match=r"K: expected shape \(4, 4\)"):
        as_square_operator(sp.eye(3), "K", size=4)
    with pytest.raises(DimensionError, match="M: expected a square matrix"):
        as_square_operator(np.zeros((2, 3)), "M")


def test_as_vector_and_scalar():
    assert as_vector(2.0, "x").shape == (1,)
    with pytest.raises(DimensionError, match="x: expected length 3, got length 2"):
        as_vector([1, 2], "x", length=3)
    with pytest.raises(ValidationError, match=r"dt: expected a positive number, got -1\.0 s"):
        as_scalar(-1, "dt", positive=True, unit="s")
    with pytest.raises(ValidationError, match="dt: expected a finite number, got nan"):
        as_scalar(float("nan"), "dt")
    with pytest.raises(ValidationError, match="expected a number, got a bool"):
        as_scalar(True, "dt")
    with pytest.raises(ValidationError, match="expected a non-negative"):
        as_scalar(-0.1, "zeta", nonnegative=True)


def test_signal_array_time_first_with_transpose_hint():
    assert as_signal_array(np.arange(4.0), "u").shape == (4, 1)
    with pytest.raises(DimensionError, match="is it transposed"):
        as_signal_array(np.zeros((2, 100)), "u", n_channels=2)
    with pytest.raises(ValidationError, match="u: contains NaN or infinite samples"):
        as_signal_array([1.0, np.inf], "u")


def test_labels():
    assert as_labels(["a", "b"], "names") == ("a", "b")
    with pytest.raises(ValidationError, match="repeated: a"):
        as_labels(["a", "a"], "names")
    with pytest.raises(ValidationError, match="single string"):
        as_labels("ab", "names")
    with pytest.raises(ValidationError, match="unknown name 'z'; expected one of: a, b"):
        index_of(("a", "b"), "z", "dof")


def test_as_count_and_as_enum_name_the_argument() -> None:
    import enum

    from fusevib.core.validation import as_count, as_enum

    assert as_count(np.int64(3), "n", minimum=1) == 3
    with pytest.raises(ValidationError, match="n: expected a positive integer, got 0"):
        as_count(0, "n", minimum=1)
    with pytest.raises(ValidationError, match="seed: expected a non-negative integer, got True"):
        as_count(True, "seed")
    with pytest.raises(ValidationError, match=r"k: expected an integer >= 4, got 2\.0"):
        as_count(2.0, "k", minimum=4)

    class Colour(enum.Enum):
        RED = "red"

    assert as_enum("red", Colour, "colour") is Colour.RED
    with pytest.raises(ValidationError, match="colour: expected one of 'red', got 'blue'"):
        as_enum("blue", Colour, "colour")
