"""State-space identification from frequency-response (FRF) data.

Frequency-domain subspace algorithm of McKelvey, Akcay and Ljung, "Subspace-based
multivariable system identification from frequency response data", IEEE TAC 41(7), 1996
(their Algorithm 2, for arbitrary frequencies):

1. Stack ``W_q(z_k) (x) G_k`` and ``W_q(z_k) (x) I_m`` over the frequencies, with
   ``W_q(z) = [1, z, ..., z^(q-1)]^T``, and split real and imaginary parts.
2. The LQ factor of ``[U; G]`` removes the input part; the SVD of ``L22`` gives the extended
   observability matrix, hence ``A`` (shift structure) and ``C`` (first block row).
3. ``B`` and ``D`` minimise ``sum_k ||G_k - D - C (z_k I - A)^-1 B||_F^2`` (linear least squares).

Continuous-time data are mapped to the unit circle by the bilinear (Tustin) transform
``z = (1 + s T/2) / (1 - s T/2)``, which is exact for FRF samples (it only warps the frequency
axis); the discrete model identified there is mapped back exactly, so the result is a
continuous-time model whose FRF interpolates the data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ComplexArray, FloatArray, as_scalar
from fusevib.identification.linalg import lstsq

#: Where the highest frequency lands on the unit circle under the automatic Tustin map (rad).
TUSTIN_TOP_ANGLE = 0.8 * math.pi


@dataclass(frozen=True)
class FrequencyIdentification:
    """Result of :func:`identify_frf`.

    Attributes
    ----------
    model : StateSpaceModel
        Continuous-time model (``dt=None``) or discrete-time with the requested ``dt``.
    singular_values : ndarray
        Singular values of the subspace step (judge the order from them).
    order : int
    horizon : int
    """

    model: StateSpaceModel
    singular_values: FloatArray
    order: int
    horizon: int


def identify_frf(
    frf: FrequencyResponse,
    order: int | None = None,
    *,
    dt: float | None = None,
    horizon: int | None = None,
    max_order: int = 20,
    feedthrough: bool = True,
) -> FrequencyIdentification:
    """Fit a state-space model to FRF samples.

    Parameters
    ----------
    frf : FrequencyResponse
        FRF samples ``H`` (n_frequencies, n_outputs, n_inputs) at ``frequencies_hz``.
    order : int, optional
        Model order; ``None`` picks the largest gap in the log singular values up to
        ``max_order``.
    dt : float, optional
        Sample time (s) of a discrete-time model; ``None`` (default) gives continuous time.
        With ``dt``, every frequency must lie below the Nyquist frequency ``1 / (2 dt)``.
    horizon : int, optional
        Block rows ``q`` of the data matrices; default ``2 * max_order / n_outputs + 2``,
        limited by the number of frequencies.
    max_order : int, default 20
        Largest order the automatic choice considers.
    feedthrough : bool, default True
        Estimate ``D``.
    """
    f = np.asarray(frf.frequencies_hz, dtype=float)
    H = np.asarray(frf.H, dtype=complex)
    n_freq, p, m = H.shape
    if n_freq < 2:
        raise ValidationError(f"frf: expected at least 2 frequencies, got {n_freq}")
    if dt is None:
        top = 2.0 * math.pi * float(f.max())
        if top <= 0.0:
            raise ValidationError("frf: expected a positive highest frequency")
        T = 2.0 * math.tan(TUSTIN_TOP_ANGLE / 2.0) / top
        z = (1.0 + 1j * math.pi * f * T) / (1.0 - 1j * math.pi * f * T)
    else:
        step = as_scalar(dt, "dt", positive=True, unit="s")
        if f.max() >= 0.5 / step:
            raise ValidationError(
                f"frf: expected frequencies below the Nyquist {0.5 / step} Hz for dt = {step} s, "
                f"got {f.max()} Hz"
            )
        z = np.exp(2j * math.pi * f * step)
    largest = max_order if order is None else order
    q = (
        horizon
        if horizon is not None
        else min(2 * largest // p + 2, max(2, (2 * n_freq * m) // (m + p) - 1))
    )
    if q * p <= largest:
        raise ValidationError(
            f"horizon: expected horizon * n_outputs > order ({largest}), got horizon {q} with {p} "
            "outputs; give more frequencies or a larger horizon"
        )
    if 2 * n_freq * m < q * (m + p):
        raise ValidationError(
            f"frf: too few frequencies ({n_freq}) for horizon {q}; need at least "
            f"{math.ceil(q * (m + p) / (2 * m))}"
        )
    powers = z[None, :] ** np.arange(q)[:, None]  # (q, n_freq)
    G = np.einsum("ak,kij->aikj", powers, H).reshape(q * p, n_freq * m)
    W = np.einsum("ak,ij->aikj", powers, np.eye(m)).reshape(q * m, n_freq * m)
    stacked = np.vstack([np.hstack([W.real, W.imag]), np.hstack([G.real, G.imag])])
    L = np.linalg.qr(stacked.T, mode="r").T  # type: ignore[attr-defined]
    L22 = L[q * m :, q * m : q * (m + p)]
    U, s, _ = np.linalg.svd(L22, full_matrices=False)
    if order is None:
        window = s[: largest + 1]
        gaps = np.log(window[:-1] / np.maximum(window[1:], 1e-300 * window[0]))
        order = int(np.argmax(gaps)) + 1
    gamma = U[:, :order]
    C = gamma[:p]
    A = lstsq(gamma[:-p], gamma[p:])
    B, D = _fit_b_d(A, C, z, H, feedthrough)
    if dt is None:
        A, B, C, D = _inverse_tustin(A, B, C, D, T)
    model = StateSpaceModel(
        A,
        B,
        C,
        D,
        dt=dt,
        input_names=frf.input_names,
        output_names=frf.output_names,
        input_units=frf.input_units,
        output_units=frf.output_units,
    )
    return FrequencyIdentification(model=model, singular_values=s, order=order, horizon=q)


def _fit_b_d(
    A: FloatArray, C: FloatArray, z: ComplexArray, H: ComplexArray, feedthrough: bool
) -> tuple[FloatArray, FloatArray]:
    n, (n_freq, p, m) = A.shape[0], H.shape
    # F[k] = C (z_k I - A)^-1, all frequencies in one batched solve of (z_k I - A)^T F[k]^T = C^T.
    resolvent_T = z[:, None, None] * np.eye(n) - A.T  # (n_freq, n, n)
    F = np.linalg.solve(resolvent_T, np.broadcast_to(C.T, (z.size, n, p))).transpose(0, 2, 1)
    blocks = [F] + ([np.broadcast_to(np.eye(p), (n_freq, p, p))] if feedthrough else [])
    regressor = np.concatenate(blocks, axis=2).reshape(n_freq * p, -1)
    target = H.reshape(n_freq * p, m)
    real_regressor = np.vstack([regressor.real, regressor.imag])
    real_target = np.vstack([target.real, target.imag])
    theta = lstsq(real_regressor, real_target)
    B: FloatArray = theta[:n]
    D: FloatArray = theta[n:] if feedthrough else np.zeros((p, m))
    return B, D


def _inverse_tustin(
    A: FloatArray, B: FloatArray, C: FloatArray, D: FloatArray, T: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Exact inverse of the bilinear map: ``G(s) = G_d((1 + sT/2) / (1 - sT/2))``.

    With ``a = 2/T`` and ``P = I + A_d``: ``A_c = a P^-1 (A_d - I)``, ``B_c = 2 a P^-2 B_d``,
    ``C_c = C_d``, ``D_c = D_d - C_d P^-1 B_d``.
    """
    a = 2.0 / T
    P = np.eye(A.shape[0]) + A
    P_inv_B = np.linalg.solve(P, B)
    Ac = np.asarray(a * np.linalg.solve(P, A - np.eye(A.shape[0])), dtype=float)
    Bc = 2.0 * a * np.linalg.solve(P, P_inv_B)
    return Ac, Bc, C, D - C @ P_inv_B
