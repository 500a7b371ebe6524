"""Modes measured or computed at named DOFs, and the modal assurance criterion between two sets.

A test measures a structure at a few points, each in one direction. A DOF is named here as in
a universal file (UFF): a node number and a direction code, 1-6 for +x, +y, +z, +rx, +ry, +rz
and negative for the opposite sense. :func:`dof_label` writes it as ``"12+z"`` or ``"3-rx"``;
:func:`parse_dof_label` reads it back. The labels are the rows of :attr:`ModeSet.mode_shapes`.

The modal assurance criterion (Allemang & Brown, *Proc. 1st IMAC*, 1982) of two shape vectors
is ``|a^H b|^2 / ((a^H a)(b^H b))``: 1 for parallel vectors (whatever their scale or complex
phase), 0 for orthogonal ones.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import ArrayInput, ComplexArray, FloatArray, as_labels, readonly

_AXES = ("x", "y", "z", "rx", "ry", "rz")
_LABEL = re.compile(r"^(\d+)([+-])(x|y|z|rx|ry|rz)$")


def dof_label(node: int, direction: int) -> str:
    """Name a measured DOF from its UFF node number and direction code.

    Parameters
    ----------
    node : int
        Node number (non-negative).
    direction : int
        UFF direction code: 1-6 for +x, +y, +z, +rx, +ry, +rz; -1 to -6 for the opposite sense.

    Returns
    -------
    str
        For example ``"12+z"`` for node 12, direction 3.
    """
    if isinstance(node, bool) or not isinstance(node, int | np.integer) or node < 0:
        raise ValidationError(f"node: expected a non-negative integer, got {node!r}")
    if (
        isinstance(direction, bool)
        or not isinstance(direction, int | np.integer)
        or not 1 <= abs(int(direction)) <= 6
    ):
        raise ValidationError(
            f"direction: expected a UFF direction code in 1..6 or -6..-1, got {direction!r}"
        )
    sign = "+" if direction > 0 else "-"
    return f"{int(node)}{sign}{_AXES[abs(int(direction)) - 1]}"


def parse_dof_label(label: str) -> tuple[int, int]:
    """Read a DOF label written by :func:`dof_label` back into ``(node, direction)``.

    Parameters
    ----------
    label : str
        For example ``"12+z"``.

    Returns
    -------
    tuple of int
        The node number and the signed UFF direction code.
    """
    match = _LABEL.match(str(label))
    if match is None:
        raise ValidationError(
            f"DOF label: expected a node number, a sign and an axis such as '12+z' or '3-rx', "
            f"got {label!r}"
        )
    code = _AXES.index(match.group(3)) + 1
    return int(match.group(1)), code if match.group(2) == "+" else -code


def _shapes(value: ArrayInput, name: str) -> ComplexArray:
    array = np.asarray(value)
    if array.ndim == 1:
        array = array[:, np.newaxis]
    if array.ndim != 2 or array.shape[0] == 0:
        raise ValidationError(
            f"{name}: expected mode shapes of shape (n_dof, n_modes), got shape {np.shape(value)}"
        )
    if not np.issubdtype(array.dtype, np.number):
        raise ValidationError(f"{name}: expected numbers, got dtype {array.dtype}")
    result = array.astype(complex)
    if not np.all(np.isfinite(result)):
        raise ValidationError(f"{name}: expected finite values, got NaN or inf")
    return result


def mac(shapes_a: ArrayInput, shapes_b: ArrayInput) -> FloatArray:
    """Modal assurance criterion between every mode of one set and every mode of another.

    Parameters
    ----------
    shapes_a : array_like, shape (n_dof, n_a)
        Mode shapes, one column per mode (real or complex); one vector is one mode.
    shapes_b : array_like, shape (n_dof, n_b)
        Mode shapes at the same DOFs, in the same order.

    Returns
    -------
    ndarray, shape (n_a, n_b)
        ``MAC[i, j] = |a_i^H b_j|^2 / ((a_i^H a_i)(b_j^H b_j))``, in [0, 1].
    """
    a = _shapes(shapes_a, "shapes_a")
    b = _shapes(shapes_b, "shapes_b")
    if a.shape[0] != b.shape[0]:
        raise ValidationError(
            f"shapes_b: expected {a.shape[0]} DOFs (rows), as in shapes_a, got {b.shape[0]}"
        )
    norm_a = np.einsum("ij,ij->j", a.conj(), a).real
    norm_b = np.einsum("ij,ij->j", b.conj(), b).real
    for name, norm in (("shapes_a", norm_a), ("shapes_b", norm_b)):
        if np.any(norm == 0.0):
            zero = int(np.flatnonzero(norm == 0.0)[0])
            raise ValidationError(f"{name}: mode {zero} is zero at every DOF; MAC is undefined")
    cross = a.conj().T @ b
    result: FloatArray = np.abs(cross) ** 2 / np.outer(norm_a, norm_b)
    return np.clip(result, 0.0, 1.0)


@dataclass(frozen=True, eq=False)
class ModeSet:
    """Modal parameters at named DOFs, modes in ascending natural frequency.

    Attributes
    ----------
    natural_frequencies_hz : ndarray, shape (n_modes,)
        Undamped natural frequencies (Hz), ascending.
    damping_ratios : ndarray, shape (n_modes,)
        Viscous damping ratios (fraction of critical).
    mode_shapes : ndarray of complex, shape (n_dof, n_modes)
        One column per mode; the scaling is the producer's (unit modal mass for an FE model,
        residues for a test), so compare shapes with :func:`mac`, which ignores scale.
    dof_labels : tuple of str
        The rows of ``mode_shapes``, named as by :func:`dof_label` where they come from a test.
    """

    natural_frequencies_hz: FloatArray
    damping_ratios: FloatArray
    mode_shapes: ComplexArray
    dof_labels: tuple[str, ...]

    def __post_init__(self) -> None:
        """Check shapes, finiteness and the order of the frequencies; store read-only arrays."""
        freq = np.asarray(self.natural_frequencies_hz, dtype=float).reshape(-1)
        zeta = np.asarray(self.damping_ratios, dtype=float).reshape(-1)
        shapes = _shapes(self.mode_shapes, "mode_shapes")
        labels = as_labels(self.dof_labels, "dof_labels", length=shapes.shape[0])
        if freq.shape[0] != shapes.shape[1]:
            raise ValidationError(
                f"natural_frequencies_hz: expected {shapes.shape[1]} values, one per mode "
                f"(column of mode_shapes), got {freq.shape[0]}"
            )
        if zeta.shape != freq.shape:
            raise ValidationError(
                f"damping_ratios: expected {freq.shape[0]} values, one per mode, got {zeta.shape[0]}"
            )
        if not (np.all(np.isfinite(freq)) and np.all(np.isfinite(zeta))):
            raise ValidationError("natural_frequencies_hz, damping_ratios: expected finite values")
        if np.any(freq < 0.0):
            raise ValidationError(
                f"natural_frequencies_hz: expected non-negative values, got {freq.min()!r}"
            )
        if np.any(np.diff(freq) < 0.0):
            raise ValidationError(
                "natural_frequencies_hz: expected ascending frequencies; sort the modes first"
            )
        object.__setattr__(self, "natural_frequencies_hz", readonly(freq))
        object.__setattr__(self, "damping_ratios", readonly(zeta))
        object.__setattr__(self, "mode_shapes", readonly(shapes))
        object.__setattr__(self, "dof_labels", labels)

    @property
    def n_modes(self) -> int:
        """Number of modes."""
        return int(self.natural_frequencies_hz.shape[0])

    def at(self, dof_labels: tuple[str, ...] | list[str]) -> ComplexArray:
        """Mode shapes at the given DOFs, in their order, shape (len(dof_labels), n_modes)."""
        rows = []
        for label in dof_labels:
            if label not in self.dof_labels:
                raise ValidationError(
                    f"dof_labels: {label!r} is not among this mode set's DOFs "
                    f"({', '.join(self.dof_labels[:6])}{', ...' if len(self.dof_labels) > 6 else ''})"
                )
            rows.append(self.dof_labels.index(label))
        result: ComplexArray = self.mode_shapes[rows, :]
        return result
