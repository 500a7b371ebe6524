"""Convert and check user input once, with errors that say what was expected and what was given.

Every public function and data type of fusevib passes its array arguments through these
helpers (the pattern of python-control's ``_ssmatrix``): the error names the argument,
the expected shape or range, and what it got.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Sequence
from typing import Any, TypeVar, cast

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from fusevib.core.exceptions import DimensionError, ValidationError

_E = TypeVar("_E", bound=enum.Enum)

FloatArray = NDArray[np.float64]
#: Anything numpy converts to an array (lists, tuples, arrays, scalars).
ArrayInput = ArrayLike
ComplexArray = NDArray[np.complex128]

Shape = tuple[int | None, ...]


def _describe_shape(shape: Shape) -> str:
    return "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"


def readonly(array: NDArray[Any]) -> NDArray[Any]:
    """Return ``array`` with its write flag cleared (a view when possible, never a copy)."""
    view = array.view()
    view.setflags(write=False)
    return view


def as_matrix(
    value: Any,
    name: str,
    *,
    shape: Shape | None = None,
    finite: bool = True,
) -> FloatArray:
    """Convert ``value`` to a read-only 2-D float array and check it.

    Parameters
    ----------
    value : array_like
        Anything :func:`numpy.asarray` accepts; a scalar becomes a 1 x 1 matrix.
    name : str
        Name of the argument, used in error messages (e.g. ``"B"``).
    shape : tuple of (int or None), optional
        Expected shape; ``None`` entries accept any size.
    finite : bool, default True
        Reject NaN and infinite entries.

    Returns
    -------
    numpy.ndarray, shape (rows, cols)
        A read-only float64 copy.

    Raises
    ------
    DimensionError
        If ``value`` is not 2-D (after promoting scalars) or its shape differs from ``shape``.
    ValidationError
        If ``value`` is not numeric, or contains NaN/inf while ``finite`` is set.
    """
    if sp.issparse(value):
        raise ValidationError(f"{name}: expected a dense array, got a scipy sparse matrix")
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValidationError(
            f"{name}: expected a real numeric matrix, got {type(value).__name__}"
        ) from exc
    if array.ndim == 0:
        array = array.reshape(1, 1)
    if array.ndim != 2:
        raise DimensionError(
            f"{name}: expected a 2-D matrix, got an array with shape {array.shape}"
        )
    _check_shape(array.shape, shape, name)
    if finite and not np.all(np.isfinite(array)):
        raise ValidationError(f"{name}: contains NaN or infinite entries")
    return readonly(array)


def as_square_operator(
    value: Any, name: str, *, size: int | None = None
) -> FloatArray | sp.csr_array:
    """Convert a structural matrix (M, C or K) to a read-only dense array or a CSR sparse array.

    Sparse input stays sparse (``scipy.sparse.csr_array``); dense input becomes a read-only
    float64 array. The matrix must be square, finite and, when ``size`` is given, of that size.
    """
    if sp.issparse(value):
        matrix: sp.csr_array = sp.csr_array(cast(Any, value), dtype=np.float64)
        if matrix.shape[0] != matrix.shape[1]:
            raise DimensionError(f"{name}: expected a square matrix, got shape {matrix.shape}")
        if size is not None and matrix.shape[0] != size:
            raise DimensionError(f"{name}: expected shape ({size}, {size}), got {matrix.shape}")
        if not np.all(np.isfinite(matrix.data)):
            raise ValidationError(f"{name}: contains NaN or infinite entries")
        return matrix
    expected: Shape = (size, size) if size is not None else (None, None)
    dense = as_matrix(value, name, shape=expected)
    if dense.shape[0] != dense.shape[1]:
        raise DimensionError(f"{name}: expected a square matrix, got shape {dense.shape}")
    return dense


def as_vector(
    value: Any, name: str, *, length: int | None = None, finite: bool = True
) -> FloatArray:
    """Convert ``value`` to a read-only 1-D float array of the given length (scalars become length 1)."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValidationError(
            f"{name}: expected a real numeric vector, got {type(value).__name__}"
        ) from exc
    if array.ndim == 0:
        array = array.reshape(1)
    if array.ndim != 1:
        raise DimensionError(
            f"{name}: expected a 1-D vector, got an array with shape {array.shape}"
        )
    if length is not None and array.shape[0] != length:
        raise DimensionError(f"{name}: expected length {length}, got length {array.shape[0]}")
    if finite and not np.all(np.isfinite(array)):
        raise ValidationError(f"{name}: contains NaN or infinite entries")
    return readonly(array)


def as_signal_array(
    value: Any, name: str, *, n_channels: int | None = None, copy: bool = True
) -> FloatArray:
    """Convert a signal to a read-only ``(n_samples, n_channels)`` float array.

    A 1-D array is taken as one channel. Time runs along the first axis, everywhere in fusevib.
    The array is a copy, unless ``copy=False`` and ``value`` is already a float64 array: then
    it is a read-only view (for a function that only reads it, so that a long record is not
    duplicated).
    """
    try:
        array = np.array(value, dtype=np.float64) if copy else np.asarray(value, np.float64)
    except (TypeError, ValueError) as exc:
        raise ValidationError(
            f"{name}: expected a real numeric array, got {type(value).__name__}"
        ) from exc
    if array.ndim == 1:
        array = array.reshape(-1, 1)
    if array.ndim != 2:
        raise DimensionError(
            f"{name}: expected shape (n_samples, n_channels), got an array with shape {array.shape}"
        )
    if n_channels is not None and array.shape[1] != n_channels:
        hint = ""
        if array.shape[0] == n_channels:
            hint = " (is it transposed? signals are time-first: (n_samples, n_channels))"
        raise DimensionError(
            f"{name}: expected {n_channels} channels (columns), got shape {array.shape}{hint}"
        )
    if not np.all(np.isfinite(array)):
        raise ValidationError(f"{name}: contains NaN or infinite samples")
    return readonly(array)


def as_scalar(
    value: Any,
    name: str,
    *,
    positive: bool = False,
    nonnegative: bool = False,
    unit: str = "",
) -> float:
    """Convert ``value`` to a finite float, optionally required positive or non-negative."""
    if isinstance(value, bool):
        raise ValidationError(f"{name}: expected a number, got a bool")
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ValidationError(f"{name}: expected a number, got {value!r}") from exc
    suffix = f" {unit}" if unit else ""
    if not math.isfinite(number):
        raise ValidationError(f"{name}: expected a finite number, got {number}{suffix}")
    if positive and number <= 0.0:
        raise ValidationError(f"{name}: expected a positive number, got {number}{suffix}")
    if nonnegative and number < 0.0:
        raise ValidationError(f"{name}: expected a non-negative number, got {number}{suffix}")
    return number


def as_count(value: Any, name: str, *, minimum: int = 0) -> int:
    """Convert ``value`` to an int (numpy's too, never a bool) of at least ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        kind = {0: "a non-negative integer", 1: "a positive integer"}.get(
            minimum, f"an integer >= {minimum}"
        )
        raise ValidationError(f"{name}: expected {kind}, got {value!r}")
    return int(value)


def as_enum(value: Any, kind: type[_E], name: str) -> _E:
    """Return ``value`` as a member of the enum ``kind``, given as a member or by its value."""
    if isinstance(value, kind):
        return value
    try:
        return kind(value)
    except ValueError:
        allowed = ", ".join(repr(member.value) for member in kind)
        raise ValidationError(f"{name}: expected one of {allowed}, got {value!r}") from None


def as_labels(value: Iterable[Any], name: str, *, length: int | None = None) -> tuple[str, ...]:
    """Convert ``value`` to a tuple of unique, non-empty strings of the given length."""
    if isinstance(value, str):
        raise ValidationError(
            f"{name}: expected a sequence of names, got the single string {value!r}"
        )
    labels = tuple(value)
    for label in labels:
        if not isinstance(label, str) or not label:
            raise ValidationError(f"{name}: expected non-empty strings, got {label!r}")
    if length is not None and len(labels) != length:
        raise DimensionError(f"{name}: expected {length} names, got {len(labels)}")
    seen: set[str] = set()
    repeated: set[str] = set()
    for label in labels:
        (repeated if label in seen else seen).add(label)
    duplicates = sorted(repeated)
    if duplicates:
        raise ValidationError(f"{name}: names must be unique, repeated: {', '.join(duplicates)}")
    return labels


def default_labels(prefix: str, count: int) -> tuple[str, ...]:
    """Names ``prefix1 ... prefixN`` for unnamed channels."""
    return tuple(f"{prefix}{i + 1}" for i in range(count))


def index_of(labels: Sequence[str], wanted: str, name: str) -> int:
    """Position of ``wanted`` in ``labels``, or a :class:`ValidationError` listing the valid names."""
    try:
        return list(labels).index(wanted)
    except ValueError:
        raise ValidationError(
            f"{name}: unknown name {wanted!r}; expected one of: {', '.join(labels)}"
        ) from None


def _check_shape(actual: tuple[int, ...], expected: Shape | None, name: str) -> None:
    if expected is None:
        return
    if len(actual) != len(expected) or any(
        e is not None and a != e for a, e in zip(actual, expected, strict=True)
    ):
        raise DimensionError(
            f"{name}: expected shape {_describe_shape(expected)}, got {tuple(actual)}"
        )
