"""Identified discrete-time models in physical terms: continuous time and modal parameters."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ComplexArray, FloatArray


class ContinuousMethod(enum.Enum):
    """Discrete-to-continuous conversion."""

    #: Exact inverse of zero-order-hold sampling (matrix logarithm).
    ZOH = "zoh"
    #: Inverse bilinear (Tustin) map.
    TUSTIN = "tustin"


def to_continuous(
    model: StateSpaceModel, method: ContinuousMethod = ContinuousMethod.ZOH
) -> StateSpaceModel:
    """Return the continuous-time model whose sampling gives ``model``.

    ``ZOH`` inverts ``[[A, B], [0, I]] = expm([[Ac, Bc], [0, 0]] dt)`` with the principal matrix
    logarithm: it needs no pole of ``A`` on the negative real axis (poles there have no real
    continuous-time counterpart: the model was sampled too slowly). ``K`` is dropped.
    """
    if model.dt is None:
        raise ValidationError("model: expected a discrete-time model, got continuous time")
    method = ContinuousMethod(method)
    n, m, dt = model.n_states, model.n_inputs, model.dt
    if method is ContinuousMethod.ZOH:
        poles = model.poles()
        if np.any((np.abs(poles.imag) < 1e-12) & (poles.real <= 0.0)):
            raise ModelError(
                "model: a pole lies on the negative real axis; it has no continuous-time ZOH "
                "equivalent (use method=TUSTIN or sample faster)"
            )
        block = np.zeros((n + m, n + m))
        block[:n, :n], block[:n, n:], block[n:, n:] = model.A, model.B, np.eye(m)
        log = scipy.linalg.logm(block) / dt
        Ac, Bc = np.real(log[:n, :n]), np.real(log[:n, n:])
        return model.replace(A=Ac, B=Bc, K=None, dt=None)
    a = 2.0 / dt
    P = np.eye(n) + model.A
    P_inv_B = np.linalg.solve(P, model.B)
    return model.replace(
        A=a * np.linalg.solve(P, model.A - np.eye(n)),
        B=2.0 * a * np.linalg.solve(P, P_inv_B),
        D=model.D - model.C @ P_inv_B,
        K=None,
        dt=None,
    )


@dataclass(frozen=True)
class ModalParameters:
    """Modes of a model, sorted by natural frequency; one entry per complex pair.

    Attributes
    ----------
    poles : ndarray of complex, shape (n_modes,)
        Continuous-time poles ``s`` (1/s), the one with non-negative imaginary part.
    natural_frequencies_hz : ndarray, shape (n_modes,)
        ``|s| / (2 pi)``.
    damping_ratios : ndarray, shape (n_modes,)
        ``-Re(s) / |s|``.
    """

    poles: ComplexArray
    natural_frequencies_hz: FloatArray
    damping_ratios: FloatArray


def modal_parameters(model: StateSpaceModel) -> ModalParameters:
    """Natural frequencies and damping ratios of a continuous or discrete model.

    Discrete poles map to continuous ones by ``s = ln(z) / dt`` (exact for ZOH sampling).
    """
    z = model.poles()
    if model.dt is None:
        s = z
    else:
        if np.any(z == 0):
            raise ModelError("model: a pole at z = 0 has no continuous-time equivalent")
        s = np.log(z.astype(complex)) / model.dt
    keep = s[s.imag >= -1e-12 * np.maximum(1.0, np.abs(s))]
    keep = keep[np.argsort(np.abs(keep))]
    wn = np.abs(keep)
    zeta = np.where(wn > 0, -keep.real / np.where(wn > 0, wn, 1.0), 1.0)
    return ModalParameters(
        poles=keep, natural_frequencies_hz=wn / (2.0 * np.pi), damping_ratios=zeta
    )
