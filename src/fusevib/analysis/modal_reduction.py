"""Modal reduction of a large structural model to a small state space, with modal damping.

With ``n`` mass-normalised modes ``X`` (``X^T M X = I``, ``X^T K X = diag(omega^2)``) and modal
damping ratios ``zeta`` (the damping the thesis assumes: 5 % on every mode), the modal
coordinates ``q`` obey ``q'' + 2 zeta omega q' + omega^2 q = X^T F``. States ``[q, q']``:

    A = [[0, I], [-diag(omega^2), -diag(2 zeta omega)]],  B = [[0], [X_in^T]],
    C = [X_out, 0]  (displacements)  or  [0, X_out]  (velocities).

Truncation leaves out the static contribution of the higher modes; keep enough modes for the
frequency band of interest (the response to forces well below the highest kept mode is
accurate).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fusevib.analysis.modal import ModalResult
from fusevib.analysis.state_space import ResponseQuantity
from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.structural import StructuralModel
from fusevib.core.validation import index_of


def modal_state_space(
    model: StructuralModel,
    modal: ModalResult,
    input_dofs: Sequence[str],
    output_dofs: Sequence[str],
    *,
    damping_ratio: float | Sequence[float] = 0.05,
    damping_terms: Sequence[float] | np.ndarray | None = None,
    quantity: ResponseQuantity = ResponseQuantity.DISPLACEMENT,
    load_vectors: np.ndarray | None = None,
    input_names: Sequence[str] = (),
    output_vectors: np.ndarray | None = None,
    output_names: Sequence[str] = (),
    output_units: Sequence[str] = (),
) -> StateSpaceModel:
    """Continuous state space of the modal model (see the module docstring).

    Parameters
    ----------
    model : StructuralModel
        The structure the modes belong to (for DOF labels and units).
    modal : ModalResult
        Its modes (``modal_analysis(model, n_modes=...)``).
    input_dofs : sequence of str
        DOFs where a force (N) or moment (N m) acts; inputs ``F_<dof>``.
    output_dofs : sequence of str
        DOFs whose displacement (m, rad) or velocity is output.
    damping_ratio : float or sequence of float, default 0.05
        Modal damping ratio, one for all modes or one per mode.
    damping_terms : sequence of float, optional
        Instead of ``damping_ratio``: the modal damping terms ``2 zeta_r omega_r`` (1/s), one
        per mode, e.g. ``alpha + beta omega_r^2`` for Rayleigh damping (which damps a
        rigid-body mode too, where no ratio exists).
    quantity : ResponseQuantity
        ``DISPLACEMENT`` or ``VELOCITY``.
    load_vectors : ndarray, shape (n_dof, n_inputs), optional
        Instead of ``input_dofs``: each input applies this nodal load pattern per unit (e.g. a
        force with the moment of its offset). ``input_names`` then names the inputs.
    input_names : sequence of str
        Names of the ``load_vectors`` inputs (default ``u1 ..``).
    output_vectors : ndarray, shape (n_extra, n_dof), optional
        More outputs, each a linear reading of the DOF vector (e.g. wing curvature at a span
        station, :func:`fusevib.structure.fe.wing_fields.wing_field`), after ``output_dofs``.
    output_names, output_units : sequence of str
        Names and units of the ``output_vectors`` outputs (default ``r1 ..``, no unit).
    """
    X = modal.mode_shapes
    n = X.shape[1]
    omega = modal.natural_frequencies_rad_s
    if damping_terms is None:
        zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (n,))
        if np.any(zeta < 0.0) or np.any(zeta >= 1.0):
            raise ValidationError(f"damping_ratio: expected ratios in [0, 1), got {zeta.tolist()}")
        terms = 2.0 * zeta * omega
    else:
        terms = np.asarray(damping_terms, dtype=float)
        if terms.shape != (n,) or np.any(terms < 0.0):
            raise ValidationError(
                f"damping_terms: expected {n} non-negative values (1/s), got {terms.tolist()}"
            )
    rows_out = [index_of(model.dof_labels, dof, "output_dofs") for dof in output_dofs]
    readings = X[rows_out]
    names_out = tuple(output_dofs)
    units_out = tuple(model.dof_units[i] for i in rows_out)
    if output_vectors is not None:
        extra = np.asarray(output_vectors, dtype=float)
        if extra.ndim != 2 or extra.shape[1] != model.n_dof:
            raise ValidationError(
                f"output_vectors: expected shape (n_outputs, {model.n_dof}), got {extra.shape}"
            )
        readings = np.vstack([readings, extra @ X])
        names_out += tuple(output_names) or tuple(f"r{j + 1}" for j in range(extra.shape[0]))
        units_out += tuple(output_units) or ("",) * extra.shape[0]
    if load_vectors is None:
        rows_in = [index_of(model.dof_labels, dof, "input_dofs") for dof in input_dofs]
        modal_loads = X[rows_in].T
        names_in = tuple(f"F_{dof}" for dof in input_dofs)
        units_in = tuple("N" if model.dof_units[i] == "m" else "N m" for i in rows_in)
    else:
        loads = np.asarray(load_vectors, dtype=float)
        if loads.ndim != 2 or loads.shape[0] != model.n_dof:
            raise ValidationError(
                f"load_vectors: expected shape ({model.n_dof}, n_inputs), got {loads.shape}"
            )
        modal_loads = X.T @ loads
        names_in = tuple(input_names) or tuple(f"u{j + 1}" for j in range(loads.shape[1]))
        units_in = ("N",) * loads.shape[1]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(omega**2), -np.diag(terms)]])
    B = np.vstack([np.zeros((n, modal_loads.shape[1])), modal_loads])
    if quantity is ResponseQuantity.DISPLACEMENT:
        C = np.hstack([readings, np.zeros((readings.shape[0], n))])
    elif quantity is ResponseQuantity.VELOCITY:
        C = np.hstack([np.zeros((readings.shape[0], n)), readings])
    else:
        raise ValidationError("quantity: modal_state_space outputs displacements or velocities")
    if quantity is ResponseQuantity.VELOCITY:
        units_out = tuple(f"{u}/s" for u in units_out)
    return StateSpaceModel(
        A=A,
        B=B,
        C=C,
        D=np.zeros((readings.shape[0], modal_loads.shape[1])),
        input_names=names_in,
        output_names=names_out,
        state_names=tuple(f"q{r + 1}" for r in range(n)) + tuple(f"dq{r + 1}" for r in range(n)),
        input_units=units_in,
        output_units=units_out,
    )
