"""Frequency response functions (FRF) of structural and state-space models.

The receptance (displacement per force) of ``M q'' + C q' + K q = f`` at ``omega`` (rad/s) is

* from the full matrices: ``H(omega) = (K - omega^2 M + i omega C)^-1``;
* from a classically damped modal model (``X^T M X = I``)::

    H(omega) = sum_r x_r x_r^T / (omega_r^2 - omega^2 + 2 i zeta_r omega_r omega)

  which can be truncated to the lowest modes.

Mobility (velocity) is ``i omega H`` and accelerance ``-omega^2 H`` (:class:`FrfQuantity`
names the three FRFs; every function here takes it or the
:class:`~fusevib.analysis.state_space.ResponseQuantity` it measures). At 0 Hz the receptance is
the static flexibility ``K^-1`` and, lightly damped, ``|H|`` peaks near the damped
frequencies ``omega_d``. Phase is in degrees in (-180, 180], the convention ``x = |H| F
cos(omega t + phase)`` for ``f = F cos(omega t)``.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.analysis.modal import ModalResult
from fusevib.analysis.state_space import ResponseQuantity, input_matrix
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.structural import StructuralModel, dense
from fusevib.core.validation import (
    ArrayInput,
    ComplexArray,
    FloatArray,
    as_vector,
    index_of,
    readonly,
)


class FrfQuantity(enum.Enum):
    """The three FRFs of a structure, by the response they measure per unit force."""

    RECEPTANCE = "receptance"  # displacement per force, m/N
    MOBILITY = "mobility"  # velocity per force, m/s/N
    ACCELERANCE = "accelerance"  # acceleration per force, m/s^2/N

    @property
    def response_quantity(self) -> ResponseQuantity:
        """The response this FRF measures: displacement, velocity or acceleration."""
        return {
            FrfQuantity.RECEPTANCE: ResponseQuantity.DISPLACEMENT,
            FrfQuantity.MOBILITY: ResponseQuantity.VELOCITY,
            FrfQuantity.ACCELERANCE: ResponseQuantity.ACCELERATION,
        }[self]


def _response_quantity(quantity: ResponseQuantity | FrfQuantity) -> ResponseQuantity:
    if isinstance(quantity, FrfQuantity):
        return quantity.response_quantity
    if isinstance(quantity, ResponseQuantity):
        return quantity
    raise ValidationError(
        f"quantity: expected a ResponseQuantity or an FrfQuantity, got {quantity!r}"
    )


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """A sampled FRF matrix.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (n_frequencies,)
        Frequencies (Hz).
    H : ndarray of complex, shape (n_frequencies, n_outputs, n_inputs)
        Output per input (e.g. m/N for receptance).
    output_names, input_names : tuple of str
        Channel names.
    output_units, input_units : tuple of str
        SI units of each channel; the FRF of output i to input j is in
        ``output_units[i] / input_units[j]``.
    """

    frequencies_hz: ArrayInput
    H: ComplexArray
    output_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_units: tuple[str, ...] = ()
    input_units: tuple[str, ...] = ()

    @property
    def magnitude(self) -> FloatArray:
        """``|H|``, shape (n_frequencies, n_outputs, n_inputs)."""
        return np.abs(self.H)

    @property
    def phase_deg(self) -> FloatArray:
        """Phase of ``H`` (degrees, in (-180, 180])."""
        return np.degrees(np.angle(self.H))

    def pair(self, output: str, input: str) -> ComplexArray:
        """FRF of one output to one input, shape (n_frequencies,)."""
        i = index_of(self.output_names, output, "output")
        j = index_of(self.input_names, input, "input")
        return self.H[:, i, j]


def _frequency_grid(frequencies_hz: ArrayInput) -> FloatArray:
    f = as_vector(frequencies_hz, "frequencies_hz")
    if np.any(f < 0.0):
        raise ValidationError(f"frequencies_hz: expected frequencies >= 0 Hz, got {f.min()}")
    return f


def _derivative_factor(omega: FloatArray, quantity: ResponseQuantity) -> ComplexArray:
    factor = {
        ResponseQuantity.DISPLACEMENT: np.ones_like(omega, dtype=complex),
        ResponseQuantity.VELOCITY: 1j * omega,
        ResponseQuantity.ACCELERATION: -(omega**2) + 0j,
    }[quantity]
    return np.asarray(factor, dtype=complex)


def _structural_channels(
    model_labels: Sequence[str],
    dof_units: Sequence[str],
    input_dofs: Sequence[str],
    output_dofs: Sequence[str] | None,
    quantity: ResponseQuantity,
) -> tuple[list[int], tuple[str, ...], tuple[str, ...]]:
    out = list(model_labels) if output_dofs is None else list(output_dofs)
    rows = [index_of(model_labels, dof, "output_dofs") for dof in out]
    names = tuple(quantity.channel_name(dof) for dof in out)
    units = tuple(quantity.unit(dof_units[i]) for i in rows)
    for dof in input_dofs:
        index_of(model_labels, dof, "input_dofs")
    return rows, names, units


def frf_full(
    model: StructuralModel,
    input_dofs: Sequence[str],
    frequencies_hz: ArrayInput,
    *,
    output_dofs: Sequence[str] | None = None,
    quantity: ResponseQuantity | FrfQuantity = ResponseQuantity.DISPLACEMENT,
) -> FrequencyResponse:
    """FRF from the full matrices, ``(K - omega^2 M + i omega C)^-1`` at each frequency.

    Parameters
    ----------
    model : StructuralModel
        The structure (any damping, classical or not).
    input_dofs : sequence of str
        DOFs where a unit force (N) is applied; one input each, named ``F_<dof>``.
    frequencies_hz : array_like, shape (n_frequencies,)
        Frequencies (Hz), ``>= 0``.
    output_dofs : sequence of str, optional
        Response DOFs (all by default).
    quantity : ResponseQuantity or FrfQuantity, default DISPLACEMENT
        Receptance (m/N), mobility (m/s/N) or accelerance (m/s^2/N).

    Returns
    -------
    FrequencyResponse
        ``H`` of shape (n_frequencies, n_outputs, n_inputs); outputs named as
        :meth:`ResponseQuantity.channel_name` names them, inputs ``F_<dof>`` (N).
    """
    quantity = _response_quantity(quantity)
    f = _frequency_grid(frequencies_hz)
    rows, names, units = _structural_channels(
        model.dof_labels, model.dof_units, input_dofs, output_dofs, quantity
    )
    S = input_matrix(model, input_dofs)
    M, K, C = dense(model.M), dense(model.K), dense(model.C)
    omega = 2.0 * np.pi * f
    H = np.empty((f.shape[0], len(rows), S.shape[1]), dtype=complex)
    for k, w in enumerate(omega):
        dynamic = K - w**2 * M + 1j * w * C
        try:
            H[k] = np.linalg.solve(dynamic, S)[rows]
        except np.linalg.LinAlgError:
            raise ModelError(
                f"model: dynamic stiffness is singular at {f[k]} Hz (an undamped resonance or a "
                "rigid-body mode at 0 Hz)"
            ) from None
    H *= _derivative_factor(omega, quantity)[:, None, None]
    return FrequencyResponse(
        frequencies_hz=readonly(f),
        H=readonly(H),
        output_names=names,
        input_names=tuple(f"F_{d}" for d in input_dofs),
        output_units=units,
        input_units=("N",) * S.shape[1],
    )


def frf_modal(
    modal: ModalResult,
    input_dofs: Sequence[str],
    frequencies_hz: ArrayInput,
    *,
    output_dofs: Sequence[str] | None = None,
    quantity: ResponseQuantity | FrfQuantity = ResponseQuantity.DISPLACEMENT,
    dof_units: Sequence[str] | None = None,
) -> FrequencyResponse:
    """FRF by modal superposition, ``sum_r x_r x_r^T / (omega_r^2 - omega^2 + i omega c_r)``.

    ``c_r = 2 zeta_r omega_r`` is the modal damping. Using a subset of modes (a
    :class:`ModalResult` from ``modal_analysis(model, n_modes=...)``) truncates the sum.

    Parameters
    ----------
    modal : ModalResult
        Classically damped modal model.
    input_dofs, frequencies_hz, output_dofs, quantity
        As in :func:`frf_full`.
    dof_units : sequence of str, optional
        Unit of each DOF (``"m"`` by default), for the output units.

    Returns
    -------
    FrequencyResponse
        As :func:`frf_full`'s.
    """
    quantity = _response_quantity(quantity)
    if not modal.classically_damped:
        raise ModelError(
            "modal: modal-superposition FRF needs classical damping; use frf_full for this model"
        )
    f = _frequency_grid(frequencies_hz)
    units_in = tuple(dof_units) if dof_units is not None else ("m",) * len(modal.dof_labels)
    rows, names, units = _structural_channels(
        modal.dof_labels, units_in, input_dofs, output_dofs, quantity
    )
    cols = [index_of(modal.dof_labels, dof, "input_dofs") for dof in input_dofs]
    X = modal.mode_shapes
    omega = 2.0 * np.pi * f
    wr = modal.natural_frequencies_rad_s
    denominator = wr[None, :] ** 2 - omega[:, None] ** 2 + 1j * omega[:, None] * modal.modal_damping
    if np.any(denominator == 0.0):
        raise ModelError(
            "modal: FRF is infinite at an undamped natural frequency in frequencies_hz "
            "(or at 0 Hz with a rigid-body mode)"
        )
    H = np.einsum("ir,fr,jr->fij", X[rows], 1.0 / denominator, X[cols])
    H *= _derivative_factor(omega, quantity)[:, None, None]
    return FrequencyResponse(
        frequencies_hz=readonly(f),
        H=readonly(H),
        output_names=names,
        input_names=tuple(f"F_{d}" for d in input_dofs),
        output_units=units,
        input_units=("N",) * len(cols),
    )


def frf_state_space(
    model: StateSpaceModel,
    frequencies_hz: ArrayInput,
    *,
    quantity: ResponseQuantity | FrfQuantity = ResponseQuantity.DISPLACEMENT,
) -> FrequencyResponse:
    """FRF ``C (s I - A)^-1 B + D`` of a state-space model at ``s = i omega``.

    For a discrete model, ``s I`` becomes ``z I`` with ``z = exp(i omega dt)``; frequencies
    must then be below the Nyquist frequency ``1 / (2 dt)``.

    Parameters
    ----------
    model : StateSpaceModel
        The system; its outputs are the displacements (m, rad) when ``quantity`` is not
        displacement.
    frequencies_hz : array_like, shape (n_frequencies,)
        Frequencies (Hz), ``>= 0``.
    quantity : ResponseQuantity or FrfQuantity, default DISPLACEMENT
        The model's own outputs (receptance, for displacement outputs), or their first
        (mobility, ``i omega H``) or second (accelerance, ``-omega^2 H``) time derivative.

    Returns
    -------
    FrequencyResponse
        ``H`` of shape (n_frequencies, n_outputs, n_inputs), outputs and inputs named as the
        model's; output units get ``/s`` or ``/s^2`` with the derivative.
    """
    kind = _response_quantity(quantity)
    f = _frequency_grid(frequencies_hz)
    omega = 2.0 * np.pi * f
    if model.is_discrete:
        assert model.dt is not None
        nyquist = 0.5 / model.dt
        if np.any(f > nyquist):
            raise ValidationError(
                f"frequencies_hz: expected frequencies up to the Nyquist {nyquist} Hz, got {f.max()}"
            )
        points = np.exp(1j * omega * model.dt)
    else:
        points = 1j * omega
    n = model.n_states
    H = np.empty((f.shape[0], model.n_outputs, model.n_inputs), dtype=complex)
    for k, s in enumerate(points):
        try:
            H[k] = model.C @ np.linalg.solve(s * np.eye(n) - model.A, model.B) + model.D
        except np.linalg.LinAlgError:
            raise ModelError(f"model: a pole lies on the frequency axis at {f[k]} Hz") from None
    H *= _derivative_factor(omega, kind)[:, None, None]
    return FrequencyResponse(
        frequencies_hz=readonly(f),
        H=readonly(H),
        output_names=model.output_names,
        input_names=model.input_names,
        output_units=tuple(kind.unit(unit) if unit else unit for unit in model.output_units),
        input_units=model.input_units,
    )
