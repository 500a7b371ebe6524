"""Output-error least squares for ``B``, ``D`` and the initial states, given ``A`` and ``C``.

With ``A`` and ``C`` fixed, the simulated output
``y[k] = C A^k x0 + sum_l C A^(k-1-l) B u[l] + D u[k]`` is linear in ``B``, ``D`` and ``x0``, so
the ``B``, ``D``, ``x0`` minimising the simulation error ``sum ||y - yhat||^2`` solve one linear
least-squares problem (the estimate MATLAB's n4sid makes with ``Focus='simulation'``).

Its regressors are the inputs filtered by the modes of ``A``. In modal coordinates
(``A = V diag(lambda) V^-1``) each mode ``q`` is a first-order filter ``1 / (z - lambda_q)``;
a complex pair needs one complex filter, i.e. two real signals. So ``n`` real signals per input
span every regressor, and the normal equations are assembled from their Gram
(``O(N (n m)^2)`` flops) rather than from the ``(N p) x (n m + p m)`` regression matrix, whose
size would grow with the number of outputs too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.propagation import MODAL_CONDITION_LIMIT, propagate
from fusevib.core.recursion import SHARED_BLOCK, filter_shared_into
from fusevib.core.validation import FloatArray
from fusevib.identification.filtered_gram import FilteredGram


@dataclass(frozen=True)
class ModalFilters:
    """The modes of ``A`` and the real coefficients that map filtered signals to regressors.

    Attributes
    ----------
    poles : ndarray, shape (n_signals,)
        One pole per real mode and one per complex pair (the one with positive imaginary part,
        listed twice: its real and imaginary signal).
    imaginary : ndarray of bool, shape (n_signals,)
        True where the signal is the imaginary part of the pair's complex filter output.
    T : ndarray, shape (n_outputs, n_signals, n_states)
        Regressor of ``B[r, i]`` on output ``j``: ``sum_s T[j, s, r] * signal[s, i]``.
    """

    poles: np.ndarray
    imaginary: np.ndarray
    T: FloatArray

    @property
    def slots(self) -> np.ndarray:
        """Signal index of each filter's real part: one per real pole and per complex pair."""
        return np.flatnonzero(~self.imaginary)

    @property
    def has_imag(self) -> np.ndarray:
        """Whether each filter (:attr:`slots`) has an imaginary signal, the one after its slot."""
        following = np.append(self.imaginary[1:], False)
        return np.asarray(following[self.slots], dtype=bool)

    @classmethod
    def from_matrices(cls, A: FloatArray, C: FloatArray) -> ModalFilters:
        """Build the filters from the modes of ``A`` and their share of ``C``.

        Parameters
        ----------
        A : ndarray, shape (n_states, n_states)
            Discrete-time state matrix.
        C : ndarray, shape (n_outputs, n_states)
            Output matrix.

        Returns
        -------
        ModalFilters

        Raises
        ------
        ModelError
            If the eigenvectors of ``A`` are nearly dependent (repeated poles).
        """
        eigenvalues, V = np.linalg.eig(A)
        if np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
            raise ModelError(
                "A: its eigenvectors are nearly dependent (repeated poles); "
                "choose another order or horizon"
            )
        W = np.linalg.inv(V)
        CV = C @ V
        poles, imaginary, rows = [], [], []
        used = np.zeros(eigenvalues.size, dtype=bool)
        for q, lam in enumerate(eigenvalues):
            if used[q]:
                continue
            used[q] = True
            # a[j, r] = (C V)[j, q] (V^-1)[q, r]: the mode's share of C (zI - A)^-1 e_r.
            a = np.outer(CV[:, q], W[q])
            if abs(lam.imag) <= 1e-12 * max(1.0, abs(lam)):
                poles.append(lam.real)
                imaginary.append(False)
                rows.append(a.real)
                continue
            partner = int(np.argmin(np.where(used, np.inf, np.abs(eigenvalues - np.conj(lam)))))
            used[partner] = True
            if lam.imag < 0:
                lam, a = np.conj(lam), np.conj(a)
            # mode + conjugate = 2 Re(a * psi) = 2 (Re a) Re psi - 2 (Im a) Im psi.
            poles += [lam, lam]
            imaginary += [False, True]
            rows += [2.0 * a.real, -2.0 * a.imag]
        T: FloatArray = np.stack(rows, axis=1)  # (p, n_signals, n)
        return cls(poles=np.asarray(poles), imaginary=np.asarray(imaginary), T=T)

    def signals(
        self, u: FloatArray, out: FloatArray, carry: np.ndarray | None = None
    ) -> np.ndarray:
        """Filter the inputs by each mode, into ``out`` of shape (n_signals, n_inputs, n_samples).

        ``psi_q[k] = lambda_q^k psi_q[0] + sum_{l < k} lambda_q^(k-1-l) u[l]``, where
        ``psi_q[0]`` is ``carry`` (zero by default): the state a previous chunk of the same
        record ended in, so that a long record can be filtered a chunk at a time. ``out`` is
        channels first (each signal's rows are the inputs), so the filters write into it
        directly; each ``out[s]`` must be C-contiguous.

        Parameters
        ----------
        u : ndarray, shape (n_samples, n_inputs)
            Inputs.
        out : ndarray, shape (n_signals, n_inputs, n_samples)
            Receives the real and imaginary parts of each mode's filtered inputs.
        carry : ndarray of complex, shape (n_filters, n_inputs), optional
            The filter states to start from.

        Returns
        -------
        ndarray, shape (n_filters, n_inputs), complex
            The state after the last sample, to carry into the next chunk.
        """
        slots = self.slots
        return filter_shared_into(
            self.poles[slots].astype(complex),
            np.ascontiguousarray(u.T),
            [out[s] for s in slots],
            [out[s + 1] if imag else None for s, imag in zip(slots, self.has_imag, strict=True)],
            carry,
        )

    def free_response(self, n_samples: int, offset: int = 0) -> FloatArray:
        """``lambda_q^k`` for ``k = offset .. offset + n_samples - 1``, channels first.

        Returns
        -------
        ndarray, shape (n_signals, n_samples)
            Row ``s``: the real part of signal ``s``'s pole to the power ``k``, or its
            imaginary part for the second signal of a complex pair.
        """
        k = np.arange(offset, offset + n_samples)[None, :]
        slots = self.slots  # one power per real pole and complex pair
        poles = self.poles[slots].astype(complex)
        zero = poles == 0
        powers = np.exp(np.log(np.where(zero, 1.0, poles))[:, None] * k)
        powers[zero] = (k == 0).astype(float)
        values: FloatArray = np.empty((self.poles.size, n_samples))
        values[slots] = powers.real
        values[slots[self.has_imag] + 1] = powers[self.has_imag].imag
        return values


#: Memory (bytes) of the filtered-signal array per chunk of a record: a long record is
#: filtered and accumulated into the normal equations a chunk at a time, so memory does not
#: grow with its length. With the signals laid out channels first, 8 MiB and 64 MiB ran alike
#: (300,000 samples x 60 inputs, 10 states: 3.5 to 4.2 s each, three runs of both), so the
#: smaller, which also fits this machine's 35.8 MiB cache, is kept.
CHUNK_BYTES = 8 * 2**20
#: The fewest samples per chunk.
MIN_CHUNK_SAMPLES = 4096

#: Poles at or beyond this magnitude make the simulation-error regression ill-posed (its
#: regressors grow as ``|z|^N``); the predictor form is used instead. Poles inside the
#: circle, however close (an integrator identified at 0.9999999, or one reflected inside by
#: ``stable=True``), keep the simulation-error estimate.
MARGINAL_POLE = 1.0


#: ``B``, ``D`` and one ``x0`` per experiment.
BDX0 = tuple[FloatArray, FloatArray, list[FloatArray]]


def fit_b_d_x0(
    A: FloatArray,
    C: FloatArray,
    u: tuple[FloatArray, ...],
    y: tuple[FloatArray, ...],
    *,
    feedthrough: bool,
    estimate_x0: bool,
) -> BDX0:
    """Least-squares ``B``, ``D`` and one ``x0`` per experiment, given ``A`` and ``C``.

    See :func:`fit_b_d_x0_each`, of which this is the one-choice case.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix (fixed).
    C : ndarray, shape (p, n)
        Output matrix (fixed).
    u, y : tuple of ndarray, shapes (N_e, m) and (N_e, p)
        Experiments.
    feedthrough : bool
        Estimate ``D``; otherwise ``D = 0``.
    estimate_x0 : bool
        Estimate each experiment's initial state; otherwise it is zero.

    Returns
    -------
    B : ndarray, shape (n, m)
    D : ndarray, shape (p, m)
    x0 : list of ndarray, shape (n,) each
    """
    return fit_b_d_x0_each(A, C, u, y, feedthroughs=(feedthrough,), estimate_x0=estimate_x0)[
        feedthrough
    ]


def fit_b_d_x0_each(
    A: FloatArray,
    C: FloatArray,
    u: tuple[FloatArray, ...],
    y: tuple[FloatArray, ...],
    *,
    feedthroughs: tuple[bool, ...],
    estimate_x0: bool,
) -> dict[bool, BDX0]:
    """Least-squares ``B``, ``D`` and ``x0`` given ``A`` and ``C``, with and/or without ``D``.

    The normal equations with ``D`` contain those without it (drop ``D``'s rows and columns),
    so both estimates come from one pass over the data: a held-out choice of the direct
    term costs one regression, not two.

    For a stable ``A`` they minimise the simulation error (:func:`fit_simulation`). When a
    pole of ``A`` is on or outside the unit circle (an integrator, a rigid-body mode, an
    open-loop-unstable plant) the simulation's regressors grow without bound, so the
    estimate is made in predictor form instead: with an observer gain ``K`` that makes
    ``Abar = A - K C`` stable (the steady Kalman gain of ``(A, C)`` with unit noise
    covariances, from the discrete Riccati equation),
    ``x[k+1] = Abar x[k] + (B - K D) u[k] + K y[k]`` and ``yhat[k] = C x[k] + D u[k]`` are
    linear in ``B' = B - K D``, ``D`` and ``x0``, with bounded regressors. So
    :func:`fit_simulation` on ``(Abar, C)`` and the target ``y - C x_y`` (``x_y`` the
    response of ``Abar`` to ``K y``) gives ``B'``, ``D``, ``x0``, and ``B = B' + K D``.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix (fixed).
    C : ndarray, shape (p, n)
        Output matrix (fixed).
    u, y : tuple of ndarray, shapes (N_e, m) and (N_e, p)
        Experiments.
    feedthroughs : tuple of bool
        The choices to estimate: ``True`` estimates ``D``, ``False`` sets ``D = 0``.
    estimate_x0 : bool
        Estimate each experiment's initial state; otherwise it is zero.

    Returns
    -------
    dict of bool to (B, D, x0)
        For each choice: ``B`` (n, m), ``D`` (p, m) and the list of ``x0`` (n,).
    """
    if A.size == 0 or np.max(np.abs(np.linalg.eigvals(A))) < MARGINAL_POLE:
        return _fit_simulation_each(A, C, u, y, feedthroughs, estimate_x0)
    n, p = A.shape[0], C.shape[0]
    try:
        P = scipy.linalg.solve_discrete_are(A.T, C.T, np.eye(n), np.eye(p))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ModelError(
            "A: an unstable or marginal pole is not observable through C, so no observer "
            "can estimate B and D; choose another order"
        ) from exc
    K = np.linalg.solve(C @ P @ C.T + np.eye(p), C @ P @ A.T).T
    Abar = A - K @ C
    largest = float(np.max(np.abs(np.linalg.eigvals(Abar))))
    if not largest < 1.0:
        raise ModelError(
            f"A: its poles outside the unit circle (up to |z| = "
            f"{np.max(np.abs(np.linalg.eigvals(A))):.6g}) are not observable enough for an "
            "observer to stabilise, so B and D cannot be estimated; choose a lower order, or "
            "pass stable=True to reflect them"
        )
    targets = tuple(ye - propagate(Abar, ye @ K.T) @ C.T for ye in y)
    each = _fit_simulation_each(Abar, C, u, targets, feedthroughs, estimate_x0)
    return {d: (B_bar + K @ D, D, x0) for d, (B_bar, D, x0) in each.items()}


def fit_simulation(
    A: FloatArray,
    C: FloatArray,
    u: tuple[FloatArray, ...],
    y: tuple[FloatArray, ...],
    *,
    feedthrough: bool,
    estimate_x0: bool,
) -> tuple[FloatArray, FloatArray, list[FloatArray]]:
    """Least-squares ``B``, ``D``, ``x0`` minimising the simulation error, given ``A``, ``C``.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix (fixed, stable).
    C : ndarray, shape (p, n)
        Output matrix (fixed).
    u, y : tuple of ndarray, shapes (N_e, m) and (N_e, p)
        Experiments.
    feedthrough : bool
        Estimate ``D``; otherwise ``D = 0``.
    estimate_x0 : bool
        Estimate each experiment's initial state; otherwise it is zero.

    Returns
    -------
    B : ndarray, shape (n, m)
    D : ndarray, shape (p, m)
    x0 : list of ndarray, shape (n,) each
    """
    return _fit_simulation_each(A, C, u, y, (feedthrough,), estimate_x0)[feedthrough]


def _fit_simulation_each(
    A: FloatArray,
    C: FloatArray,
    u: tuple[FloatArray, ...],
    y: tuple[FloatArray, ...],
    feedthroughs: tuple[bool, ...],
    estimate_x0: bool,
) -> dict[bool, BDX0]:
    """:func:`fit_simulation` for each choice of the direct term, from one pass over the data."""
    n, m, p = A.shape[0], u[0].shape[1], C.shape[0]
    filters = ModalFilters.from_matrices(A, C)
    n_exp = len(u)
    extra = n_exp if estimate_x0 else 0
    m_ext = m + extra  # the initial states act as extra inputs (an impulse just before k = 0)
    n_sig = filters.poles.size
    gram = FilteredGram(filters, m, m_ext, p)
    ZZ = np.zeros((m + p, m + p))  # sum [u, y] [u, y]^T
    chunk = max(MIN_CHUNK_SAMPLES, int(CHUNK_BYTES // (8 * n_sig * m_ext)))
    chunk = max(SHARED_BLOCK, chunk - chunk % SHARED_BLOCK)  # whole blocks, filled in place
    distinct = gram.poles  # one per real pole and complex pair
    for e, (u_all, y_all) in enumerate(zip(u, y, strict=True)):
        carry = None
        for start in range(0, u_all.shape[0], chunk):  # one chunk unless the record is long
            ue, ye = u_all[start : start + chunk], y_all[start : start + chunk]
            S = np.empty((n_sig, m_ext, ue.shape[0]))  # channels first: the filters' layout
            carry = filters.signals(ue, S[:, :m], carry)
            if extra:
                S[:, m:] = 0.0
                S[:, m + e] = filters.free_response(ue.shape[0], offset=start)
            z = np.hstack([ue, ye])
            gram.add(S.reshape(n_sig * m_ext, ue.shape[0]), z)
            ZZ += z.T @ z
        # The filter states at the record's ends: zero and ``carry`` for the inputs; one and
        # ``lambda^N`` for this record's initial-state column.
        first = np.zeros((distinct.size, m_ext), dtype=complex)
        last = np.zeros((distinct.size, m_ext), dtype=complex)
        if carry is not None:
            last[:, :m] = carry
        if extra:
            first[:, m + e] = 1.0
            last[:, m + e] = distinct ** u_all.shape[0]
        gram.add_record(first, last)
    UU, UY = ZZ[:m, :m], ZZ[:m, m:]
    P = gram.gram(UU)
    SU, SY = gram.SU, gram.SY
    T = filters.T  # (p, s, r)
    P4 = P.reshape(n_sig, m_ext, n_sig, m_ext)
    normal_bb = np.einsum("jsr,sitk,jtR->riRk", T, P4, T, optimize=True).reshape(
        n * m_ext, n * m_ext
    )
    rhs_b = np.einsum("jsr,sij->ri", T, SY.reshape(n_sig, m_ext, p), optimize=True).ravel()
    estimates: dict[bool, BDX0] = {}
    for feedthrough in dict.fromkeys(feedthroughs):
        if feedthrough:
            cross = np.einsum("jsr,sik->rijk", T, SU.reshape(n_sig, m_ext, m), optimize=True)
            cross = cross.reshape(n * m_ext, p * m)
            normal_dd = np.kron(np.eye(p), UU)
            normal = np.block([[normal_bb, cross], [cross.T, normal_dd]])
            rhs = np.concatenate([rhs_b, UY.T.ravel()])
        else:
            normal, rhs = normal_bb, rhs_b
        theta = _solve_normal(normal, rhs)
        B_ext = theta[: n * m_ext].reshape(n, m_ext)
        D = theta[n * m_ext :].reshape(p, m) if feedthrough else np.zeros((p, m))
        x0 = (
            [B_ext[:, m + e].copy() for e in range(n_exp)] if estimate_x0 else [np.zeros(n)] * n_exp
        )
        estimates[feedthrough] = (B_ext[:, :m].copy(), D, x0)
    return estimates


def _solve_normal(normal: FloatArray, rhs: FloatArray) -> FloatArray:
    """Solve symmetric positive semi-definite normal equations, scaled for conditioning."""
    diag = np.sqrt(np.clip(np.diag(normal), 0.0, None))
    if np.any(diag == 0.0):
        raise ValidationError(
            "data: some parameters have no effect on the outputs (an input or mode is never "
            "excited); the data are singular for this model"
        )
    scaled = normal / np.outer(diag, diag)
    try:
        factor = scipy.linalg.cho_factor(scaled, lower=True)
        solution = scipy.linalg.cho_solve(factor, rhs / diag)
    except np.linalg.LinAlgError:
        solution = scipy.linalg.lstsq(scaled, rhs / diag)[0]
    result: FloatArray = solution / diag
    return result
