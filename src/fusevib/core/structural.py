"""The second-order structural model ``M q'' + C q' + K q = f``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import (
    FloatArray,
    as_labels,
    as_square_operator,
    default_labels,
    index_of,
)

Operator = FloatArray | sp.csr_array

#: Relative tolerance used to call a structural matrix symmetric.
SYMMETRY_RTOL = 1e-10


def dense(matrix: Operator) -> FloatArray:
    """Return ``matrix`` as a dense float64 array (a no-op for dense input)."""
    if sp.issparse(matrix):
        return np.asarray(matrix.toarray(), dtype=np.float64)
    return np.asarray(matrix, dtype=np.float64)


def _check_symmetric(matrix: Operator, name: str) -> None:
    if isinstance(matrix, np.ndarray):
        asym_norm = float(np.max(np.abs(matrix - matrix.T), initial=0.0))
        scale = float(np.max(np.abs(matrix), initial=0.0))
    else:
        difference = sp.csr_array(matrix - matrix.T)
        asym_norm = float(abs(difference).max()) if difference.nnz else 0.0
        scale = float(abs(matrix).max()) if matrix.nnz else 0.0
    if asym_norm > SYMMETRY_RTOL * max(scale, np.finfo(float).tiny):
        raise ValidationError(
            f"{name}: expected a symmetric matrix, got max |{name} - {name}^T| = {asym_norm:.6g} "
            f"(max |{name}| = {scale:.6g})"
        )


@dataclass(frozen=True, eq=False)
class StructuralModel:
    """Linear structural dynamics ``M q'' + C q' + K q = f(t)``.

    Parameters
    ----------
    M : array_like or scipy.sparse matrix, shape (n_dof, n_dof)
        Mass matrix (kg, kg m, kg m^2 by DOF kind). Symmetric, positive definite.
    K : array_like or scipy.sparse matrix, shape (n_dof, n_dof)
        Stiffness matrix (N/m, N/rad, N m/rad). Symmetric, positive semi-definite.
    C : array_like or scipy.sparse matrix, shape (n_dof, n_dof), optional
        Viscous damping matrix (N s/m, ...). Symmetric (passive dashpots and modal or Rayleigh
        damping all give a symmetric ``C``). Zero when omitted.
    dof_labels : sequence of str, optional
        One unique name per DOF, e.g. ``("x1", "x2", "x3")``. Default ``q1 ... qN``.
    dof_units : sequence of str, optional
        Unit of each DOF's displacement, ``"m"`` or ``"rad"``. Default ``"m"`` for all.
    description : str, optional
        Free text, e.g. where the model comes from.

    Notes
    -----
    The matrices are stored as read-only float64 arrays, or as CSR sparse arrays when given
    sparse. The damping matrix of the thesis (Table 4 / Eq. 2.26) is not symmetric and is
    therefore rejected here; see ``docs/thesis-errata.md``.
    """

    M: Operator
    K: Operator
    C: Operator = field(default=None)  # type: ignore[assignment]
    dof_labels: tuple[str, ...] = ()
    dof_units: tuple[str, ...] = ()
    description: str = ""

    def __post_init__(self) -> None:
        """Check the matrices (square, symmetric, positive masses), labels and units; store them."""
        M = as_square_operator(self.M, "M")
        n = M.shape[0]
        if n == 0:
            raise ValidationError("M: expected at least one degree of freedom, got a 0 x 0 matrix")
        K = as_square_operator(self.K, "K", size=n)
        if self.C is None:
            C: Operator = sp.csr_array((n, n)) if sp.issparse(M) else np.zeros((n, n))
        else:
            C = as_square_operator(self.C, "C", size=n)
        for matrix, name in ((M, "M"), (K, "K"), (C, "C")):
            _check_symmetric(matrix, name)
        labels = (
            as_labels(self.dof_labels, "dof_labels", length=n)
            if self.dof_labels
            else (default_labels("q", n))
        )
        units = tuple(self.dof_units) if self.dof_units else ("m",) * n
        if len(units) != n:
            raise ValidationError(f"dof_units: expected {n} units, got {len(units)}")
        bad = [u for u in units if u not in ("m", "rad")]
        if bad:
            raise ValidationError(f"dof_units: expected 'm' or 'rad' for each DOF, got {bad[0]!r}")
        diag = M.diagonal()
        if np.any(diag <= 0.0):
            first = int(np.flatnonzero(diag <= 0.0)[0])
            raise ValidationError(
                f"M: expected a positive mass on every DOF, got M[{first},{first}] = {diag[first]} "
                f"for DOF {labels[first]!r}"
            )
        object.__setattr__(self, "M", M)
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "dof_labels", labels)
        object.__setattr__(self, "dof_units", units)

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return int(self.M.shape[0])

    @property
    def is_sparse(self) -> bool:
        """True when the matrices are stored sparse."""
        return bool(sp.issparse(self.M))

    def dof_index(self, label: str) -> int:
        """Index of the DOF called ``label``."""
        return index_of(self.dof_labels, label, "dof")

    def with_damping(self, C: Any) -> StructuralModel:
        """Return a copy of this model with damping matrix ``C`` (N s/m)."""
        return StructuralModel(
            M=self.M,
            K=self.K,
            C=C,
            dof_labels=self.dof_labels,
            dof_units=self.dof_units,
            description=self.description,
        )
