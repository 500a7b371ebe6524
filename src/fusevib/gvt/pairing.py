"""Pair test modes with model modes by their shapes: one-to-one, by the modal assurance criterion.

:func:`pair_modes` computes the MAC of every test mode with every model mode at the test's
DOFs and solves the assignment problem on ``1 - MAC`` (the Hungarian method,
:func:`scipy.optimize.linear_sum_assignment`): the pairs maximise the sum of their MACs, each
mode used at most once, so two test modes never claim the same model mode. A pair whose MAC is
below ``min_mac`` is dropped: that test mode stays unpaired (no model mode looks like it).

Shapes alone can be ambiguous: a few sensors may see two modes alike (a fuselage pitch mode
and a wing torsion mode coupled with it look the same on the fuselage's vertical sensors,
MAC 1). The assignment's cost therefore adds ``frequency_weight |f_model - f_test| / f_test``
to ``1 - MAC``: with the default 0.1, a MAC better by 0.1 outweighs a 100 % frequency
difference, so the shapes decide and the frequencies break ties.

Shapes are compared at the test's DOF labels; a model DOF measured in the opposite sense
(``"12-z"`` for the model's ``"12+z"``) is used negated. A model mode that does not move the
test's DOFs at all (zero shape there) has MAC 0 with every test mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize
from numpy.typing import NDArray

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import ComplexArray, FloatArray, readonly
from fusevib.gvt.modeset import ModeSet, dof_label, parse_dof_label

IntArray = NDArray[np.int64]

#: Default lowest MAC of an accepted pair (0.6 is a common acceptance level for a GVT pair).
MIN_MAC = 0.6
#: Default weight of the relative frequency difference in the assignment's cost.
FREQUENCY_WEIGHT = 0.1


@dataclass(frozen=True, eq=False)
class ModePairing:
    """Which test mode goes with which model mode.

    Attributes
    ----------
    test_indices, model_indices : ndarray of int, shape (n_pairs,)
        Paired modes (0-based columns of the test and model mode sets), in test order.
    mac : ndarray, shape (n_pairs,)
        MAC of each pair.
    test_frequencies_hz, model_frequencies_hz : ndarray, shape (n_pairs,)
        The paired modes' natural frequencies (Hz).
    unpaired_test : tuple of int
        Test modes with no model mode of MAC ``>= min_mac``.
    mac_matrix : ndarray, shape (n_test_modes, n_model_modes)
        MAC of every test mode with every model mode.
    min_mac : float
        The acceptance level used.
    """

    test_indices: IntArray
    model_indices: IntArray
    mac: FloatArray
    test_frequencies_hz: FloatArray
    model_frequencies_hz: FloatArray
    unpaired_test: tuple[int, ...]
    mac_matrix: FloatArray
    min_mac: float

    @property
    def n_pairs(self) -> int:
        """Number of pairs."""
        return int(self.test_indices.shape[0])

    @property
    def frequency_errors(self) -> FloatArray:
        """Relative frequency errors ``(f_model - f_test) / f_test`` of the pairs (-)."""
        result: FloatArray = (
            self.model_frequencies_hz - self.test_frequencies_hz
        ) / self.test_frequencies_hz
        return result


def shapes_at(modes: ModeSet, dof_labels: tuple[str, ...], name: str = "model") -> ComplexArray:
    """Shapes of ``modes`` at ``dof_labels``, a DOF found in the opposite sense negated.

    Parameters
    ----------
    modes : ModeSet
        The modes to read.
    dof_labels : tuple of str
        The DOFs wanted, as ``dof_label(node, direction)``.
    name : str, default "model"
        What ``modes`` is, for messages.

    Returns
    -------
    ndarray of complex, shape (len(dof_labels), n_modes)
    """
    index = {label: i for i, label in enumerate(modes.dof_labels)}
    rows = np.zeros((len(dof_labels), modes.n_modes), dtype=complex)
    for r, label in enumerate(dof_labels):
        if label in index:
            rows[r] = modes.mode_shapes[index[label]]
            continue
        node, code = parse_dof_label(label)
        opposite = dof_label(node, -code)
        if opposite not in index:
            raise ValidationError(
                f"{name} modes: test DOF {label!r} is not among its DOFs "
                f"({', '.join(modes.dof_labels[:6])}{', ...' if modes.n_modes > 6 else ''})"
            )
        rows[r] = -modes.mode_shapes[index[opposite]]
    return rows


def safe_mac(shapes_a: ComplexArray, shapes_b: ComplexArray) -> FloatArray:
    """MAC matrix (n_a, n_b) of two shape sets at the same DOFs, 0 for a zero shape."""
    norm_a = np.einsum("ij,ij->j", shapes_a.conj(), shapes_a).real
    norm_b = np.einsum("ij,ij->j", shapes_b.conj(), shapes_b).real
    scale_a = max(float(norm_a.max(initial=0.0)), np.finfo(float).tiny)
    scale_b = max(float(norm_b.max(initial=0.0)), np.finfo(float).tiny)
    # A shape below 1e-24 of the largest in energy (1e-12 in amplitude) is round-off: zero.
    live_a, live_b = norm_a > 1e-24 * scale_a, norm_b > 1e-24 * scale_b
    cross = np.abs(shapes_a.conj().T @ shapes_b) ** 2
    result = np.zeros(cross.shape)
    outer = np.outer(np.where(live_a, norm_a, 1.0), np.where(live_b, norm_b, 1.0))
    mask = np.outer(live_a, live_b)
    result[mask] = cross[mask] / outer[mask]
    return np.clip(result, 0.0, 1.0)


def pair_modes(
    test: ModeSet,
    model: ModeSet,
    *,
    min_mac: float = MIN_MAC,
    frequency_weight: float = FREQUENCY_WEIGHT,
) -> ModePairing:
    """Pair test modes with model modes one-to-one, by MAC, frequency breaking ties.

    Parameters
    ----------
    test : ModeSet
        Measured modes; their DOF labels are the ones compared.
    model : ModeSet
        Model modes at (at least) the test's DOFs.
    min_mac : float, default MIN_MAC (0.6)
        A pair with a lower MAC is dropped and its test mode left unpaired; in [0, 1].
    frequency_weight : float, default FREQUENCY_WEIGHT (0.1)
        Weight of ``|f_model - f_test| / f_test`` added to ``1 - MAC`` in the assignment's
        cost (0: shapes only).

    Returns
    -------
    ModePairing
        The pairs, their MACs and frequencies, the unpaired test modes and the MAC matrix.
    """
    if isinstance(min_mac, bool) or not isinstance(min_mac, int | float):
        raise ValidationError(f"min_mac: expected a number in [0, 1], got {min_mac!r}")
    if not 0.0 <= float(min_mac) <= 1.0:
        raise ValidationError(f"min_mac: expected a number in [0, 1], got {min_mac!r}")
    if (
        isinstance(frequency_weight, bool)
        or not isinstance(frequency_weight, int | float)
        or not 0.0 <= float(frequency_weight) < math.inf
    ):
        raise ValidationError(
            f"frequency_weight: expected a non-negative number, got {frequency_weight!r}"
        )
    if np.any(test.natural_frequencies_hz <= 0.0):
        raise ValidationError("test: expected natural frequencies above 0 Hz (no rigid modes)")
    matrix = safe_mac(test.mode_shapes, shapes_at(model, test.dof_labels))
    f_test = test.natural_frequencies_hz[:, np.newaxis]
    spread = np.abs(model.natural_frequencies_hz[np.newaxis, :] - f_test) / f_test
    cost = 1.0 - matrix + float(frequency_weight) * spread
    rows, cols = scipy.optimize.linear_sum_assignment(cost)
    keep = matrix[rows, cols] >= float(min_mac)
    rows, cols = rows[keep], cols[keep]
    order = np.argsort(rows)
    rows, cols = rows[order].astype(np.int64), cols[order].astype(np.int64)
    unpaired = tuple(int(i) for i in range(test.n_modes) if i not in set(rows.tolist()))
    return ModePairing(
        test_indices=readonly(rows),
        model_indices=readonly(cols),
        mac=readonly(matrix[rows, cols]),
        test_frequencies_hz=readonly(test.natural_frequencies_hz[rows].copy()),
        model_frequencies_hz=readonly(model.natural_frequencies_hz[cols].copy()),
        unpaired_test=unpaired,
        mac_matrix=readonly(matrix),
        min_mac=float(min_mac),
    )
