"""Poly-reference least-squares complex-frequency (pLSCF, PolyMAX) poles and LSFD mode shapes.

The estimator of Guillaume et al., "A poly-reference implementation of the least-squares
complex frequency-domain estimator", *Proc. IMAC XXI*, 2003, and Peeters et al., "The PolyMAX
frequency-domain method: a new standard for modal parameter estimation?", *Shock and
Vibration* 11, 2004.

**Model.** Each output ``o`` is a row ``H_o(w)`` (1 x m, ``m`` references) of a right
matrix-fraction model with a common matrix denominator::

    H_o(w) = B_o(z) A(z)^-1,   B_o(z) = sum_r z^r beta_or,   A(z) = sum_r z^r alpha_r,
    z = exp(-i w dt),   r = 0 .. p

with real ``beta_or`` (1 x m) and ``alpha_r`` (m x m); ``p`` is the model order and
``dt = 1 / (2 f_max)`` puts the band's top frequency at the Nyquist frequency.

**Normal equations.** The linearised error ``B_o - H_o A`` is minimised over every output with
unit weights. With ``X_k = [z_k^0 .. z_k^p]`` and ``Y_ok = -X_k (x) H_o(w_k)``, the blocks are
``R = Re(X^H X)``, ``S_o = Re(X^H Y_o)`` and ``T_o = Re(Y_o^H Y_o)``. Eliminating the
numerators leaves the reduced normal equations ``M alpha = 0`` with
``M = sum_o (T_o - S_o^T R^-1 S_o)``, solved with ``alpha_p = I``.

**Poles.** The eigenvalues ``z_r`` of the companion matrix of ``A^T`` (last block row
``-alpha_0^T .. -alpha_{p-1}^T``) give the continuous poles ``lambda_r = -ln(z_r) / dt``
(rad/s); its eigenvectors' first block gives the participation factors ``l_r`` (m,).

**Physical poles** (:func:`physical`): ``Im(lambda) > 0`` (one of each conjugate pair; the
coefficients are real, so the roots come in exact conjugate pairs), ``Re(lambda) < 0``
(stable), hence ``0 < zeta < 1`` with ``zeta = -Re(lambda) / |lambda|``, and the undamped
natural frequency ``|lambda| / (2 pi)`` inside the fitted band.

**Mode shapes** (:func:`lsfd`, least-squares frequency domain): with the poles and
participation factors fixed, the shapes ``psi_r`` (n_outputs,) and real residual terms are
linear in::

    H_o(w) = sum_r [psi_or l_r^T / (i w - lambda_r) + conj(psi_or) l_r^H / (i w - conj(lambda_r))]
             + sum_q c_oq (i w)^{n_q}

where the powers ``n_q`` are the lower and upper residuals of the measured quantity
(:data:`RESIDUAL_POWERS`): ``(-2, 0)`` for receptance, ``(-1, 1)`` for mobility and ``(0, 2)``
for accelerance (the receptance's ``LR / (i w)^2`` and constant ``UR`` times ``(i w)^k``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.analysis.frequency import FrfQuantity
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.validation import ComplexArray, FloatArray

#: Lower- and upper-residual powers of ``i w`` in the LSFD fit, per measured FRF quantity.
RESIDUAL_POWERS: dict[FrfQuantity, tuple[int, int]] = {
    FrfQuantity.RECEPTANCE: (-2, 0),
    FrfQuantity.MOBILITY: (-1, 1),
    FrfQuantity.ACCELERANCE: (0, 2),
}


@dataclass(frozen=True, eq=False)
class LscfOrder:
    """The poles of one pLSCF model order.

    Attributes
    ----------
    order : int
        Polynomial order ``p`` (``p * m`` poles).
    poles : ndarray of complex, shape (p * m,)
        Continuous-time poles ``lambda`` (rad/s), physical or not.
    participation : ndarray of complex, shape (m, p * m)
        Participation factor of each pole, scaled to a largest entry of 1.
    """

    order: int
    poles: ComplexArray
    participation: ComplexArray


def sampling_time(fmax_hz: float) -> float:
    """Return the pLSCF sample time ``dt = 1 / (2 f_max)`` (s) for a band up to ``fmax_hz``."""
    if not fmax_hz > 0.0:
        raise ValidationError(f"fmax_hz: expected a positive frequency, got {fmax_hz!r}")
    return 0.5 / fmax_hz


def _check(frequencies_hz: FloatArray, H: ComplexArray) -> tuple[FloatArray, ComplexArray]:
    f = np.asarray(frequencies_hz, dtype=float).reshape(-1)
    data = np.asarray(H, dtype=complex)
    if data.ndim != 3 or data.shape[0] != f.shape[0]:
        raise ValidationError(
            f"H: expected shape (n_frequencies={f.shape[0]}, n_outputs, n_inputs), got {data.shape}"
        )
    if f.shape[0] < 2 or not np.all(np.isfinite(f)) or np.any(np.diff(f) <= 0.0):
        raise ValidationError("frequencies_hz: expected at least 2 finite ascending frequencies")
    if not np.all(np.isfinite(data)):
        raise ValidationError("H: expected finite values, got NaN or inf")
    return f, data


def lscf_poles(
    frequencies_hz: FloatArray, H: ComplexArray, orders: Sequence[int], *, dt: float | None = None
) -> list[LscfOrder]:
    """Poles and participation factors of the pLSCF model at each order.

    Parameters
    ----------
    frequencies_hz : ndarray, shape (n_frequencies,)
        Frequencies (Hz) of the band to fit, ascending.
    H : ndarray of complex, shape (n_frequencies, n_outputs, n_references)
        FRF samples; the references (inputs) are the ``m`` columns of the matrix denominator.
    orders : sequence of int
        Polynomial orders ``p >= 1`` to solve.
    dt : float, optional
        Sample time (s) of the z-domain model; default ``1 / (2 max(frequencies_hz))``.

    Returns
    -------
    list of LscfOrder
        One per order, in the order given.
    """
    f, data = _check(frequencies_hz, H)
    step = sampling_time(float(f[-1])) if dt is None else float(dt)
    n_f, n_o, m = data.shape
    wanted = [int(p) for p in orders]
    if not wanted or min(wanted) < 1:
        raise ValidationError(f"orders: expected orders >= 1, got {list(orders)!r}")
    top = max(wanted)
    if 2 * n_f * n_o < (top + 1) * (n_o + m):
        raise ValidationError(
            f"orders: order {top} needs more frequencies than the {n_f} given "
            f"(at least {math.ceil((top + 1) * (n_o + m) / (2 * n_o))})"
        )
    scale = float(np.sqrt(np.mean(np.abs(data) ** 2)))
    if scale == 0.0:
        raise ValidationError("H: every FRF value is zero")
    data = data / scale
    z = np.exp(-1j * 2.0 * np.pi * f * step)
    X = z[:, None] ** np.arange(top + 1)[None, :]  # (n_f, top + 1)
    R = (X.conj().T @ X).real
    S = np.empty((n_o, top + 1, (top + 1) * m))
    T = np.zeros(((top + 1) * m, (top + 1) * m))
    for o in range(n_o):
        Y = -(X[:, :, None] * data[:, o, None, :]).reshape(n_f, (top + 1) * m)
        S[o] = (X.conj().T @ Y).real
        T += (Y.conj().T @ Y).real
    results = []
    for p in wanted:
        rows = (p + 1) * m
        Rp = R[: p + 1, : p + 1]
        Sp = S[:, : p + 1, :rows]
        M = T[:rows, :rows].copy()
        for o in range(n_o):
            M -= Sp[o].T @ np.linalg.solve(Rp, Sp[o])
        try:
            low = -np.linalg.solve(M[: p * m, : p * m], M[: p * m, p * m : rows])
        except np.linalg.LinAlgError:
            low = -np.linalg.lstsq(M[: p * m, : p * m], M[: p * m, p * m : rows], rcond=None)[0]
        alpha = low.reshape(p, m, m)  # alpha_0 .. alpha_{p-1}
        companion = np.zeros((p * m, p * m))
        companion[: (p - 1) * m, m:] = np.eye((p - 1) * m)
        companion[(p - 1) * m :, :] = -np.hstack([a.T for a in alpha])
        roots, vectors = scipy.linalg.eig(companion)
        with np.errstate(divide="ignore", invalid="ignore"):
            poles = -np.log(roots.astype(complex)) / step
        participation = vectors[:m, :]
        peak = participation[np.argmax(np.abs(participation), axis=0), np.arange(p * m)]
        peak = np.where(peak == 0.0, 1.0, peak)
        results.append(
            LscfOrder(order=p, poles=poles.astype(complex), participation=participation / peak)
        )
    return results


def physical(poles: ComplexArray, fmin_hz: float, fmax_hz: float) -> np.ndarray:
    """Which poles are physical: upper half-plane, stable, natural frequency in the band.

    Parameters
    ----------
    poles : ndarray of complex, shape (n,)
        Continuous poles (rad/s).
    fmin_hz, fmax_hz : float
        The band (Hz); the undamped natural frequency ``|lambda| / (2 pi)`` must lie in it.

    Returns
    -------
    ndarray of bool, shape (n,)
        ``Im > 0``, ``Re < 0`` (so ``0 < zeta < 1``), finite, and ``fmin <= f_n <= fmax``.
    """
    lam = np.asarray(poles, dtype=complex)
    finite = np.isfinite(lam)
    safe = np.where(finite, lam, -1.0 + 0j)
    fn = np.abs(safe) / (2.0 * np.pi)
    keep = finite & (safe.imag > 0.0) & (safe.real < 0.0) & (fn >= fmin_hz) & (fn <= fmax_hz)
    return np.asarray(keep, dtype=bool)


def natural_frequency_hz(poles: ComplexArray) -> FloatArray:
    """Undamped natural frequencies ``|lambda| / (2 pi)`` (Hz) of continuous poles (rad/s)."""
    return np.asarray(np.abs(poles) / (2.0 * np.pi), dtype=float)


def damping_ratio(poles: ComplexArray) -> FloatArray:
    """Viscous damping ratios ``-Re(lambda) / |lambda|`` of continuous poles (rad/s)."""
    lam = np.asarray(poles, dtype=complex)
    return np.asarray(-lam.real / np.abs(lam), dtype=float)


@dataclass(frozen=True, eq=False)
class LsfdResult:
    """Result of :func:`lsfd`.

    Attributes
    ----------
    shapes : ndarray of complex, shape (n_outputs, n_modes)
        Mode shapes ``psi_r`` (residues per unit participation factor).
    residuals : ndarray, shape (2, n_outputs, n_references)
        Real lower and upper residual coefficients, for the powers ``residual_powers``.
    residual_powers : tuple of int
        Powers of ``i w`` of the residual terms.
    """

    shapes: ComplexArray
    residuals: FloatArray
    residual_powers: tuple[int, ...]


def _regressor(
    omega: FloatArray,
    poles: ComplexArray,
    participation: ComplexArray,
    powers: tuple[int, ...],
) -> FloatArray:
    """Real regressor, shape (2 n_f m, 2 n_modes + len(powers) m), for the LSFD model."""
    m = participation.shape[0]
    iw = 1j * omega[:, None]
    pos = 1.0 / (iw - poles[None, :])  # (n_f, n_modes)
    neg = 1.0 / (iw - poles.conj()[None, :])
    re = pos[:, None, :] * participation[None] + neg[:, None, :] * participation.conj()[None]
    im = 1j * (pos[:, None, :] * participation[None] - neg[:, None, :] * participation.conj()[None])
    res = [
        ((1j * omega) ** q)[:, None, None] * np.eye(m)[None, :, :] for q in powers
    ]  # (n_f, m, m) each
    columns = np.concatenate([re, im, *res], axis=2).reshape(omega.shape[0] * m, -1)
    return np.vstack([columns.real, columns.imag])


def lsfd(
    frequencies_hz: FloatArray,
    H: ComplexArray,
    poles: ComplexArray,
    participation: ComplexArray,
    *,
    residual_powers: tuple[int, ...] = RESIDUAL_POWERS[FrfQuantity.RECEPTANCE],
) -> LsfdResult:
    """Mode shapes and residuals by least squares with the poles and participation fixed.

    Parameters
    ----------
    frequencies_hz : ndarray, shape (n_frequencies,)
        Frequencies (Hz); those at 0 Hz are left out when a residual power is negative.
    H : ndarray of complex, shape (n_frequencies, n_outputs, n_references)
        FRF samples.
    poles : ndarray of complex, shape (n_modes,)
        Continuous poles (rad/s) in the upper half-plane; their conjugates are implied.
    participation : ndarray of complex, shape (n_references, n_modes)
        Participation factors.
    residual_powers : tuple of int, default (-2, 0)
        Powers of ``i w`` of the residual terms (:data:`RESIDUAL_POWERS`).

    Returns
    -------
    LsfdResult
    """
    f, data = _check(frequencies_hz, H)
    lam = np.asarray(poles, dtype=complex).reshape(-1)
    L = np.asarray(participation, dtype=complex).reshape(data.shape[2], lam.shape[0])
    if min(residual_powers, default=0) < 0:
        f, data = f[f > 0.0], data[f > 0.0]
    omega = 2.0 * np.pi * f
    n_f, n_o, m = data.shape
    n = lam.shape[0]
    A = _regressor(omega, lam, L, tuple(residual_powers))
    if A.shape[0] < A.shape[1]:
        raise ModelError(f"frf: {n_f} frequencies are too few to fit {n} modes and their residuals")
    target = data.transpose(0, 2, 1).reshape(n_f * m, n_o)
    stacked = np.vstack([target.real, target.imag])
    column_scale = np.linalg.norm(A, axis=0)
    column_scale[column_scale == 0.0] = 1.0
    solution = scipy.linalg.lstsq(A / column_scale, stacked, lapack_driver="gelsy")[0]
    theta = solution / column_scale[:, None]
    shapes = (theta[:n] + 1j * theta[n : 2 * n]).T
    residuals = theta[2 * n :].reshape(len(residual_powers), m, n_o).transpose(0, 2, 1)
    return LsfdResult(
        shapes=np.asarray(shapes, dtype=complex),
        residuals=np.asarray(residuals, dtype=float),
        residual_powers=tuple(residual_powers),
    )
