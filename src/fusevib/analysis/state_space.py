"""First-order (state-space) form of a structural model.

With the state ``z = [q; q']`` (thesis Eq. 2.24, ``z1..z3 = x1..x3``, ``z4..z6 = x1'..x3'``)::

    z' = [[0, I], [-M^-1 K, -M^-1 C]] z + [[0], [M^-1 S]] u

where ``S`` (n_dof x n_inputs) places each input force on its DOF. The outputs are the
displacements, velocities or accelerations of chosen DOFs; acceleration output has a
feed-through ``D = M^-1 S`` restricted to those DOFs.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.structural import StructuralModel, dense
from fusevib.core.validation import index_of


class ResponseQuantity(enum.Enum):
    """What a structural output measures."""

    DISPLACEMENT = "displacement"
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"

    def unit(self, dof_unit: str) -> str:
        """SI unit of this quantity for a DOF measured in ``dof_unit`` (``"m"`` or ``"rad"``)."""
        return {
            ResponseQuantity.DISPLACEMENT: dof_unit,
            ResponseQuantity.VELOCITY: f"{dof_unit}/s",
            ResponseQuantity.ACCELERATION: f"{dof_unit}/s^2",
        }[self]

    def channel_name(self, dof: str) -> str:
        """Output channel name for ``dof``: the DOF label itself for displacement."""
        return {
            ResponseQuantity.DISPLACEMENT: dof,
            ResponseQuantity.VELOCITY: f"{dof}_vel",
            ResponseQuantity.ACCELERATION: f"{dof}_acc",
        }[self]


def input_matrix(model: StructuralModel, input_dofs: Sequence[str]) -> np.ndarray:
    """Force placement matrix ``S``, shape (n_dof, n_inputs): ``S[i, j] = 1`` if input j acts on DOF i."""
    if isinstance(input_dofs, str) or not input_dofs:
        raise ValidationError(
            f"input_dofs: expected a non-empty sequence of DOF names, got {input_dofs!r}"
        )
    S = np.zeros((model.n_dof, len(input_dofs)))
    for j, dof in enumerate(input_dofs):
        S[index_of(model.dof_labels, dof, "input_dofs"), j] = 1.0
    return S


def structural_state_space(
    model: StructuralModel,
    input_dofs: Sequence[str],
    *,
    output_dofs: Sequence[str] | None = None,
    quantity: ResponseQuantity = ResponseQuantity.DISPLACEMENT,
) -> StateSpaceModel:
    """Continuous-time state space of ``model`` with forces at ``input_dofs`` as inputs.

    Parameters
    ----------
    model : StructuralModel
        The structure (dense; a large FE model is reduced to modes first).
    input_dofs : sequence of str
        DOFs where an input force (N) acts, one input each. Input names are ``F_<dof>``.
    output_dofs : sequence of str, optional
        DOFs whose response is output; all DOFs by default.
    quantity : ResponseQuantity, default DISPLACEMENT
        Displacement (m), velocity (m/s) or acceleration (m/s^2) outputs.

    Returns
    -------
    StateSpaceModel
        States ``q_<dof>`` then ``v_<dof>`` (2 n_dof states).
    """
    n = model.n_dof
    M, K, C = dense(model.M), dense(model.K), dense(model.C)
    S = input_matrix(model, input_dofs)
    out = list(model.dof_labels) if output_dofs is None else list(output_dofs)
    rows = [index_of(model.dof_labels, dof, "output_dofs") for dof in out]
    Minv_K = np.linalg.solve(M, K)
    Minv_C = np.linalg.solve(M, C)
    Minv_S = np.linalg.solve(M, S)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv_K, -Minv_C]])
    B = np.vstack([np.zeros((n, S.shape[1])), Minv_S])
    D = np.zeros((len(rows), S.shape[1]))
    if quantity is ResponseQuantity.DISPLACEMENT:
        Cout = np.hstack([np.eye(n), np.zeros((n, n))])[rows]
    elif quantity is ResponseQuantity.VELOCITY:
        Cout = np.hstack([np.zeros((n, n)), np.eye(n)])[rows]
    else:
        Cout = np.hstack([-Minv_K, -Minv_C])[rows]
        D = Minv_S[rows]
    return StateSpaceModel(
        A=A,
        B=B,
        C=Cout,
        D=D,
        input_names=tuple(f"F_{dof}" for dof in input_dofs),
        output_names=tuple(quantity.channel_name(dof) for dof in out),
        state_names=tuple(f"q_{d}" for d in model.dof_labels)
        + tuple(f"v_{d}" for d in model.dof_labels),
        input_units=("N",) * S.shape[1],
        output_units=tuple(quantity.unit(model.dof_units[i]) for i in rows),
    )
