"""Modal parameters from FRFs: natural frequencies, damping, mode shapes and participation.

:func:`extract_modes` fits the FRFs in a band at a range of model orders, builds the
:class:`~fusevib.gvt.stabilisation.StabilisationDiagram` and takes the modes it selects.

* :attr:`ModalMethod.LSCF`: pLSCF poles (:mod:`fusevib.gvt.lscf`) at polynomial orders
  ``1 .. max_order``; the shape vectors of each order come from an LSFD fit of its physical
  poles, and the final shapes from an LSFD fit of the selected poles only.
* :attr:`ModalMethod.SUBSPACE`: the frequency-domain subspace state space of
  :func:`fusevib.identification.frequency.identify_frf` (McKelvey et al., 1996) at even state
  dimensions ``2 .. max_order`` with one fixed horizon; the eigenvalues of ``A`` are the poles,
  ``C V`` (``V`` its eigenvectors) the mode shapes and the rows of ``V^-1 B`` the participation
  factors.

**Which side carries the shapes.** The shapes are taken over the larger side of the FRF
matrix: over the outputs when ``n_outputs >= n_inputs`` (shaker test, fixed references), over
the inputs otherwise (roving hammer, fixed accelerometer), by Maxwell-Betti reciprocity
(``H_ij = H_ji``); the other side is the references.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from fusevib.analysis.frequency import FrequencyResponse, FrfQuantity
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.validation import ComplexArray, FloatArray
from fusevib.gvt.lscf import RESIDUAL_POWERS, lscf_poles, lsfd, physical
from fusevib.gvt.modeset import ModeSet
from fusevib.gvt.stabilisation import StabilisationDiagram, build_diagram


class ModalMethod(enum.Enum):
    """How :func:`extract_modes` finds the poles."""

    LSCF = "lscf"  # poly-reference least-squares complex frequency (PolyMAX)
    SUBSPACE = "subspace"  # frequency-domain subspace state space (identify_frf)


#: Default highest model order: pLSCF polynomial order, or subspace number of states.
DEFAULT_MAX_ORDER: dict[ModalMethod, int] = {ModalMethod.LSCF: 40, ModalMethod.SUBSPACE: 50}


@dataclass(frozen=True, eq=False)
class ModalExtraction:
    """Result of :func:`extract_modes`.

    Attributes
    ----------
    modes : ModeSet
        The selected modes, ascending frequency, shapes over the measured DOFs.
    stabilisation : StabilisationDiagram
        The poles of every order and the selection.
    participation_factors : ndarray of complex, shape (n_references, n_modes)
        Modal participation of each reference, scaled to a largest entry of 1 (pLSCF) or as
        ``V^-1 B`` gives it (subspace).
    reference_labels : tuple of str
        The references (the FRF matrix's smaller side).
    method : ModalMethod
    quantity : FrfQuantity
        The FRF quantity the residual terms assumed.
    """

    modes: ModeSet
    stabilisation: StabilisationDiagram
    participation_factors: ComplexArray
    reference_labels: tuple[str, ...]
    method: ModalMethod
    quantity: FrfQuantity


def infer_quantity(frf: FrequencyResponse) -> FrfQuantity | None:
    """Infer the FRF quantity from the output units: m, m/s, m/s^2 or g (else None)."""
    units = {str(u).replace(" ", "").lower() for u in frf.output_units}
    if len(units) != 1:
        return None
    unit = units.pop()
    for suffix in ("/n", "n^-1"):
        if unit.endswith(suffix):
            unit = unit[: -len(suffix)]
    if unit == "m":
        return FrfQuantity.RECEPTANCE
    if unit in {"m/s", "ms^-1"}:
        return FrfQuantity.MOBILITY
    if unit in {"m/s^2", "m/s2", "m/s**2", "ms^-2", "g"}:
        return FrfQuantity.ACCELERANCE
    return None


def _band(
    frf: FrequencyResponse, fmin_hz: float | None, fmax_hz: float | None
) -> tuple[FloatArray, ComplexArray, float, float]:
    f = np.asarray(frf.frequencies_hz, dtype=float)
    H = np.asarray(frf.H, dtype=complex)
    lo = float(f[0]) if fmin_hz is None else float(fmin_hz)
    hi = float(f[-1]) if fmax_hz is None else float(fmax_hz)
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo < 0.0:
        raise ValidationError(f"fmin_hz, fmax_hz: expected finite frequencies >= 0, got {lo}, {hi}")
    if lo >= hi:
        raise ValidationError(f"fmin_hz: expected below fmax_hz ({hi} Hz), got {lo} Hz")
    keep = (f >= lo) & (f <= hi)
    if int(np.sum(keep)) < 8:
        raise ValidationError(
            f"fmin_hz, fmax_hz: expected at least 8 FRF frequencies in {lo}-{hi} Hz, got "
            f"{int(np.sum(keep))} (the FRF spans {f[0]}-{f[-1]} Hz)"
        )
    return f[keep], H[keep], lo, hi


def extract_modes(
    frf: FrequencyResponse,
    *,
    method: ModalMethod = ModalMethod.LSCF,
    fmin_hz: float | None = None,
    fmax_hz: float | None = None,
    n_modes: int | None = None,
    max_order: int | None = None,
    quantity: FrfQuantity | None = None,
) -> ModalExtraction:
    """Natural frequencies, damping ratios, mode shapes and participation from FRFs.

    Parameters
    ----------
    frf : FrequencyResponse
        FRF samples ``H`` (n_frequencies, n_outputs, n_inputs); the shapes are named by the
        larger side's channel names (UFF DOF labels such as ``"3+z"`` for a test).
    method : ModalMethod, default LSCF
        pLSCF or the frequency-domain subspace route.
    fmin_hz, fmax_hz : float, optional
        The band to fit (Hz); default the whole FRF. Modes are sought inside it.
    n_modes : int, optional
        Number of modes. ``None``: every group of poles stable in frequency, damping and MAC
        over at least :data:`~fusevib.gvt.stabilisation.MIN_CHAIN` consecutive orders (poles
        of all orders grouped by frequency, 1 % apart at most) is one mode, represented by its
        longest-chained pole; ``N``: the ``N`` best-supported groups
        (:mod:`fusevib.gvt.stabilisation` states the rule in full).
    max_order : int, optional
        Highest model order (:data:`DEFAULT_MAX_ORDER`).
    quantity : FrfQuantity, optional
        Receptance, mobility or accelerance: sets the residual terms of the LSFD fit
        (:data:`~fusevib.gvt.lscf.RESIDUAL_POWERS`). Default: from the output units
        (:func:`infer_quantity`), else receptance.

    Returns
    -------
    ModalExtraction

    Raises
    ------
    ValidationError
        A bad band, order or mode count.
    ModelError
        No stable poles, or fewer than ``n_modes``.
    """
    if not isinstance(method, ModalMethod):
        raise ValidationError(f"method: expected a ModalMethod (LSCF, SUBSPACE), got {method!r}")
    top = DEFAULT_MAX_ORDER[method] if max_order is None else max_order
    if isinstance(top, bool) or not isinstance(top, int) or top < 4:
        raise ValidationError(f"max_order: expected an integer >= 4, got {max_order!r}")
    if n_modes is not None and (
        isinstance(n_modes, bool) or not isinstance(n_modes, int) or n_modes < 1
    ):
        raise ValidationError(f"n_modes: expected a positive integer or None, got {n_modes!r}")
    if quantity is None:
        quantity = infer_quantity(frf) or FrfQuantity.RECEPTANCE
    f, H, lo, hi = _band(frf, fmin_hz, fmax_hz)
    dofs, refs = tuple(frf.output_names), tuple(frf.input_names)
    if H.shape[2] > H.shape[1]:
        H = H.transpose(0, 2, 1)
        dofs, refs = refs, dofs
    frf_sum = np.sum(np.abs(H), axis=(1, 2))
    powers = RESIDUAL_POWERS[quantity]
    if method is ModalMethod.LSCF:
        orders, poles, vectors, parts = _lscf_orders(f, H, top, lo, hi, powers)
    else:
        orders, poles, vectors, parts = _subspace_orders(f, H, top, lo, hi, dofs, refs)
    diagram = build_diagram(
        orders,
        poles,
        vectors,
        frequencies_hz=f,
        frf_sum=frf_sum,
        method=method.value,
        n_modes=n_modes,
    )
    lam = np.array([diagram.poles[i][k] for i, k in diagram.selected], dtype=complex)
    participation = np.stack([parts[i][:, k] for i, k in diagram.selected], axis=1)
    if method is ModalMethod.LSCF:
        shapes = lsfd(f, H, lam, participation, residual_powers=powers).shapes
    else:
        shapes = np.stack([diagram.vectors[i][:, k] for i, k in diagram.selected], axis=1)
    modes = ModeSet(
        natural_frequencies_hz=np.abs(lam) / (2.0 * np.pi),
        damping_ratios=-lam.real / np.abs(lam),
        mode_shapes=shapes,
        dof_labels=dofs,
    )
    return ModalExtraction(
        modes=modes,
        stabilisation=diagram,
        participation_factors=np.asarray(participation, dtype=complex),
        reference_labels=refs,
        method=method,
        quantity=quantity,
    )


def _lscf_orders(
    f: FloatArray,
    H: ComplexArray,
    top: int,
    lo: float,
    hi: float,
    powers: tuple[int, int],
) -> tuple[tuple[int, ...], list[ComplexArray], list[ComplexArray], list[ComplexArray]]:
    n_f, n_o, m = H.shape
    need = math.ceil((top + 1) * (n_o + m) / (2 * n_o))
    if n_f < need:
        raise ValidationError(
            f"max_order: order {top} needs at least {need} frequencies in the band, got {n_f}"
        )
    orders = tuple(range(1, top + 1))
    poles, vectors, parts = [], [], []
    for result in lscf_poles(f, H, orders):
        keep = physical(result.poles, lo, hi)
        lam = result.poles[keep]
        part = result.participation[:, keep]
        if lam.shape[0]:
            try:
                shapes = lsfd(f, H, lam, part, residual_powers=powers).shapes
            except ModelError:
                lam, part = lam[:0], part[:, :0]
                shapes = np.zeros((H.shape[1], 0), dtype=complex)
        else:
            shapes = np.zeros((H.shape[1], 0), dtype=complex)
        poles.append(lam)
        vectors.append(shapes)
        parts.append(part)
    return orders, poles, vectors, parts


def _subspace_orders(
    f: FloatArray,
    H: ComplexArray,
    top: int,
    lo: float,
    hi: float,
    dofs: tuple[str, ...],
    refs: tuple[str, ...],
) -> tuple[tuple[int, ...], list[ComplexArray], list[ComplexArray], list[ComplexArray]]:
    from fusevib.identification.frequency import identify_frf

    n_f, p, m = H.shape
    horizon = min(2 * top // p + 2, max(2, (2 * n_f * m) // (m + p) - 1))
    if horizon * p <= top:
        raise ValidationError(
            f"max_order: {top} states need more frequencies than the {n_f} in the band "
            f"(horizon {horizon} with {p} DOFs)"
        )
    data = FrequencyResponse(frequencies_hz=f, H=H, output_names=dofs, input_names=refs)
    orders = tuple(range(2, top + 1, 2))
    poles, vectors, parts = [], [], []
    for order in orders:
        model = identify_frf(data, order=order, horizon=horizon, max_order=top).model
        eigenvalues, V = np.linalg.eig(np.asarray(model.A, dtype=float))
        keep = physical(eigenvalues, lo, hi)
        shapes = np.asarray(model.C, dtype=float) @ V[:, keep]
        try:
            modal_inputs = np.linalg.solve(V, np.asarray(model.B, dtype=float))
        except np.linalg.LinAlgError:  # defective A: the pseudo-inverse's rows instead
            modal_inputs = np.linalg.pinv(V) @ np.asarray(model.B, dtype=float)
        part = modal_inputs[keep].T
        poles.append(eigenvalues[keep].astype(complex))
        vectors.append(shapes.astype(complex))
        parts.append(part.astype(complex))
    return orders, poles, vectors, parts
