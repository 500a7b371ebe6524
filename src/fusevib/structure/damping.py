"""Damping models that produce a symmetric viscous damping matrix ``C``.

Two classical (proportional) forms are offered, both of which keep the undamped mode shapes
as the modes of the damped system, so modal superposition stays exact:

* :class:`ModalDamping`: a damping ratio per mode, ``C = M X diag(2 zeta_r omega_r) X^T M``
  with ``X`` the mass-normalised undamped modes (``X^T M X = I``), so that
  ``X^T C X = diag(2 zeta_r omega_r)``.
* :class:`RayleighDamping`: ``C = alpha M + beta K``; mode ``r`` then has
  ``zeta_r = alpha / (2 omega_r) + beta omega_r / 2``.

Dashpots between DOFs are the third way; they are added by :func:`fusevib.structure.lumped_model`
and in general are *not* proportional.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.structural import Operator, dense
from fusevib.core.validation import FloatArray, as_scalar, as_vector


@dataclass(frozen=True)
class ModalDamping:
    """Viscous modal damping ratios (dimensionless, fraction of critical).

    Parameters
    ----------
    ratios : float or sequence of float
        One ratio for every mode, or one per mode in ascending frequency order.
        Each must be in ``[0, 1)``.
    """

    ratios: float | tuple[float, ...]

    def __post_init__(self) -> None:
        """Check that every ratio is in [0, 1); store one ratio as a float, several as a tuple."""
        values = as_vector(self.ratios, "ratios")
        if np.any(values < 0.0) or np.any(values >= 1.0):
            raise ValidationError(
                f"ratios: expected damping ratios in [0, 1), got {values.tolist()}"
            )
        stored: float | tuple[float, ...] = (
            float(values[0]) if np.ndim(self.ratios) == 0 else tuple(float(v) for v in values)
        )
        object.__setattr__(self, "ratios", stored)

    def per_mode(self, n_modes: int) -> FloatArray:
        """Damping ratio of each of ``n_modes`` modes, shape (n_modes,)."""
        if isinstance(self.ratios, float):
            return np.full(n_modes, self.ratios)
        if len(self.ratios) != n_modes:
            raise ValidationError(
                f"ratios: expected one ratio for all modes or {n_modes} ratios (one per mode), "
                f"got {len(self.ratios)}"
            )
        return np.array(self.ratios)


@dataclass(frozen=True)
class RayleighDamping:
    """Rayleigh damping ``C = alpha M + beta K``.

    Parameters
    ----------
    alpha : float
        Mass-proportional coefficient (1/s).
    beta : float
        Stiffness-proportional coefficient (s).
    """

    alpha: float
    beta: float

    def __post_init__(self) -> None:
        """Check that ``alpha`` (1/s) and ``beta`` (s) are non-negative; store them as floats."""
        object.__setattr__(
            self, "alpha", as_scalar(self.alpha, "alpha", nonnegative=True, unit="1/s")
        )
        object.__setattr__(self, "beta", as_scalar(self.beta, "beta", nonnegative=True, unit="s"))

    @classmethod
    def from_two_modes(
        cls, omega_1: float, zeta_1: float, omega_2: float, zeta_2: float
    ) -> RayleighDamping:
        """Coefficients that give ratio ``zeta_1`` at ``omega_1`` and ``zeta_2`` at ``omega_2`` (rad/s).

        Solves ``zeta_i = alpha / (2 omega_i) + beta omega_i / 2`` for ``alpha`` and ``beta``.
        """
        w1 = as_scalar(omega_1, "omega_1", positive=True, unit="rad/s")
        w2 = as_scalar(omega_2, "omega_2", positive=True, unit="rad/s")
        if np.isclose(w1, w2):
            raise ValidationError(
                f"omega_2: expected a frequency different from omega_1 = {w1} rad/s, got {w2}"
            )
        z1 = as_scalar(zeta_1, "zeta_1", nonnegative=True)
        z2 = as_scalar(zeta_2, "zeta_2", nonnegative=True)
        system = np.array([[1.0 / (2.0 * w1), w1 / 2.0], [1.0 / (2.0 * w2), w2 / 2.0]])
        alpha, beta = np.linalg.solve(system, [z1, z2])
        if alpha < 0.0 or beta < 0.0:
            raise ValidationError(
                f"zeta_1, zeta_2: ratios {z1} at {w1} rad/s and {z2} at {w2} rad/s need a negative "
                f"Rayleigh coefficient (alpha = {alpha:.6g} 1/s, beta = {beta:.6g} s)"
            )
        return cls(alpha=float(alpha), beta=float(beta))

    def ratio_at(self, omega: FloatArray | float) -> FloatArray:
        """Damping ratio at natural frequency ``omega`` (rad/s); infinite at ``omega = 0`` if alpha > 0."""
        w = np.asarray(omega, dtype=float)
        with np.errstate(divide="ignore"):
            return np.asarray(self.alpha / (2.0 * w) + self.beta * w / 2.0)


DampingSpec = ModalDamping | RayleighDamping


def damping_matrix(M: Operator, K: Operator, spec: DampingSpec) -> FloatArray:
    """Symmetric damping matrix ``C`` (N s/m) for mass ``M`` and stiffness ``K``.

    Parameters
    ----------
    M, K : array_like or sparse, shape (n_dof, n_dof)
        Mass and stiffness matrices.
    spec : ModalDamping or RayleighDamping
        The damping model.

    Returns
    -------
    numpy.ndarray, shape (n_dof, n_dof)
        Dense (modal damping fills the matrix; Rayleigh damping of a sparse model is densified,
        build ``alpha M + beta K`` directly to keep it sparse).
    """
    if isinstance(spec, RayleighDamping):
        return np.asarray(dense(spec.alpha * M + spec.beta * K))
    if isinstance(spec, ModalDamping):
        Md, Kd = dense(M), dense(K)
        try:
            eigvals, modes = scipy.linalg.eigh(Kd, Md)
        except np.linalg.LinAlgError as exc:
            raise ModelError(f"M: expected a positive definite mass matrix ({exc})") from exc
        omega = np.sqrt(np.clip(eigvals, 0.0, None))
        zeta = spec.per_mode(Md.shape[0])
        MX = Md @ modes
        C = MX @ np.diag(2.0 * zeta * omega) @ MX.T
        return np.asarray(0.5 * (C + C.T))
    raise ValidationError(
        f"damping: expected ModalDamping or RayleighDamping, got {type(spec).__name__}"
    )
