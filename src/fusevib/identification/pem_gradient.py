"""Residuals of prediction-error refinement and their analytic Jacobian (forward sensitivities).

The predictor (``K = 0`` for the simulation criterion) is

    x[k+1] = Abar x[k] + (B - K D) u[k] + K y[k],   Abar = A - K C,
    yhat[k] = C x[k] + D u[k],   e[k] = y[k] - yhat[k],

and the residual of output ``j`` is ``e_j / s_j`` (``s`` the outputs' RMS). Differentiating,
the sensitivity ``S = dx / d theta`` of every parameter obeys the same recursion,
``S[k+1] = Abar S[k] + g[k]``, with a forcing ``g`` that is a fixed vector times one of the
signals ``u_l``, ``x_i`` or ``e_j``:

=============  ================================  =================================
parameter      forcing ``g``                     direct term of ``dyhat``
=============  ================================  =================================
pole ``t``     ``(dA/dt) x`` (one block of x)
``B[i, l]``    ``e_i u_l``
``C[j, i]``    ``-K[:, j] x_i``                  ``x_i`` on output ``j``
``D[j, l]``    ``-K[:, j] u_l``                  ``u_l`` on output ``j``
``K[i, j]``    ``e_i e_j``
``x0[i]``      (initial value ``e_i``)
=============  ================================  =================================

In the eigenvector coordinates of ``Abar = V diag(mu) V^-1`` these recursions decouple into
scalar ones: every sensitivity of every output is a linear combination of the *basis* signals
``F_q[h]`` (signal ``h`` through ``1 / (z - mu_q)``, real and imaginary parts of one pole of
each conjugate pair), of ``mu_q^k`` (initial states) and of the direct signals. All the
filtering is one batched scan (the blocked scan of :mod:`fusevib.core.recursion`), whatever
the number of parameters. With ``Phi`` the ``(N, Q)`` basis and ``W_j`` the ``(Q, P)``
combination for output ``j``, ``J_j = -Phi W_j / s_j``, so the Gauss-Newton matrix is
``sum_j W_j^T (Phi^T Phi) W_j / s_j^2``: one Gram of the basis, never the ``(N p, P)`` Jacobian.
In the simulation criterion ``Abar = A`` is block diagonal in the modal coordinates, so the
basis is that of the modal blocks themselves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse

from fusevib.core.propagation import propagate
from fusevib.core.recursion import BLOCK, first_order_scan
from fusevib.core.validation import FloatArray
from fusevib.identification.pem_parameters import (
    MODAL_CONDITION_LIMIT,
    Layout,
    pole_derivatives,
    theta_to_A,
)


@dataclass(frozen=True)
class Linearisation:
    """Residuals and their Jacobian ``J = -Phi W_j / s_j`` (output ``j``) in factored form.

    Attributes
    ----------
    residual : ndarray, shape (N p,)
        Scaled residuals, sample-major (``[k p + j]``), experiments one after the other.
    basis : ndarray, shape (N, Q)
        Basis signals ``Phi``.
    weights : ndarray, shape (p, Q, P)
        ``W_j / s_j``: the scaled output sensitivities are ``basis @ weights[j]``.
    """

    residual: FloatArray
    basis: FloatArray
    weights: FloatArray

    def jacobian(self) -> FloatArray:
        """Return the explicit Jacobian ``d residual / d theta``, shape (N p, P)."""
        N = self.basis.shape[0]
        p, _, P = self.weights.shape
        J = np.empty((N, p, P))
        for j in range(p):
            J[:, j, :] = -(self.basis @ self.weights[j])
        return J.reshape(N * p, P)

    def normal_equations(self) -> tuple[FloatArray, FloatArray]:
        """``(J^T J, J^T r)`` from the basis Gram, shapes (P, P) and (P,)."""
        p, _, P = self.weights.shape
        gram = self.basis.T @ self.basis
        projected = self.basis.T @ self.residual.reshape(-1, p)  # (Q, p)
        H = np.zeros((P, P))
        g = np.zeros(P)
        for j in range(p):
            Wj = scipy.sparse.csc_matrix(self.weights[j])
            GW = np.asarray((Wj.T @ gram).T)  # (Q, P)
            H += np.asarray(Wj.T @ GW)
            g -= np.asarray(Wj.T @ projected[:, j]).ravel()
        return 0.5 * (H + H.T), g


@dataclass(frozen=True, eq=False)
class Problem:
    """The refinement's data, scaling and parameter layout.

    Attributes
    ----------
    layout : Layout
        Parameter layout.
    us, ys : list of ndarray, (N_e, m) and (N_e, p)
        Inputs and measured outputs of each experiment.
    y_scale : ndarray, shape (p,)
        Divisor of each output's residual.
    fixed_D : ndarray, shape (p, m)
        ``D`` when it is not refined.
    fixed_x0 : ndarray, shape (n n_experiments,)
        Initial states when they are not refined.
    """

    layout: Layout
    us: list[FloatArray]
    ys: list[FloatArray]
    y_scale: FloatArray
    fixed_D: FloatArray
    fixed_x0: FloatArray

    def matrices(self, theta: FloatArray) -> tuple[FloatArray, ...]:
        """Return ``A, B, C, D, K, x0s`` of ``theta`` (``x0s`` stacked, ``K = 0`` for simulation)."""
        lay = self.layout
        n, m, p = lay.n, lay.m, lay.p
        part = lay.unpack(theta)
        A = theta_to_A(part["poles"], lay.pairs, lay.reals, lay.stable)
        B = part["B"].reshape(n, m)
        C = part["C"].reshape(p, n)
        D = part["D"].reshape(p, m) if lay.feedthrough else self.fixed_D
        K = part["K"].reshape(n, p) if lay.with_k else np.zeros((n, p))
        xs = part["x0"] if lay.with_x0 else self.fixed_x0
        return A, B, C, D, K, xs

    def run(self, theta: FloatArray) -> tuple[list[FloatArray], list[FloatArray]]:
        """Predictor states and (unscaled) errors of each experiment."""
        A, B, C, D, K, xs = self.matrices(theta)
        n = self.layout.n
        states, errors = [], []
        with np.errstate(all="ignore"):  # an unstable predictor overflows: the caller checks
            for e, (u, y) in enumerate(zip(self.us, self.ys, strict=True)):
                start = xs[e * n : (e + 1) * n]
                if self.layout.with_k:
                    X = propagate(A - K @ C, u @ (B - K @ D).T + y @ K.T, start)
                else:
                    X = propagate(A, u @ B.T, start)
                states.append(X)
                errors.append(y - X @ C.T - u @ D.T)
        return states, errors

    def residual(self, theta: FloatArray) -> FloatArray:
        """Scaled residuals, shape (N p,); infinite when the predictor ``A - K C`` is unstable.

        (The prediction criterion is only meaningful for a stable predictor: with an unstable
        one, a growing free response fits the end of the record.)
        """
        if self.layout.with_k and not self.predictor_stable(theta):
            return np.full(sum(y.size for y in self.ys), np.inf)
        _, errors = self.run(theta)
        return np.concatenate([(err / self.y_scale).ravel() for err in errors])

    def predictor_stable(self, theta: FloatArray) -> bool:
        """Tell whether the predictor ``A - K C`` has all its poles inside the unit circle."""
        A, _, C, _, K, _ = self.matrices(theta)
        with np.errstate(all="ignore"):
            Abar = A - K @ C
        if not np.all(np.isfinite(Abar)):
            return False
        return bool(Abar.size == 0 or np.max(np.abs(np.linalg.eigvals(Abar))) < 1.0)

    def linearise(self, theta: FloatArray) -> Linearisation | None:
        """Residuals and analytic Jacobian at ``theta``; None when ``Abar`` is defective."""
        A, _, C, _, K, _ = self.matrices(theta)
        Abar = A - K @ C
        mu, V = np.linalg.eig(Abar)
        if not np.all(np.isfinite(mu)) or np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
            return None
        states, errors = self.run(theta)
        residual = np.concatenate([(err / self.y_scale).ravel() for err in errors])
        if not np.all(np.isfinite(residual)):
            return None
        basis = _Basis(self.layout, mu)
        blocks = [
            basis.signals(e, u, X, err, len(self.us))
            for e, (u, X, err) in enumerate(zip(self.us, states, errors, strict=True))
        ]
        phi = blocks[0] if len(blocks) == 1 else np.vstack(blocks)
        weights = basis.weights(theta, V, C, K) / self.y_scale[:, None, None]
        return Linearisation(residual=residual, basis=phi, weights=weights)


class _Basis:
    """Column layout of the basis ``Phi`` for the eigenvalues ``mu`` of ``Abar``."""

    def __init__(self, layout: Layout, mu: np.ndarray) -> None:
        self.layout = layout
        n, m, p = layout.n, layout.m, layout.p
        self.kept = np.flatnonzero(mu.imag >= 0.0)  # one pole of each conjugate pair
        self.mu = mu[self.kept]
        is_complex = self.mu.imag > 0.0
        # Each kept pole has a real part, and an imaginary part when complex: n parts in all.
        self.re_part = np.cumsum(np.where(is_complex, 2, 1)) - np.where(is_complex, 2, 1)
        self.im_q = np.flatnonzero(is_complex)
        self.im_part = self.re_part[self.im_q] + 1
        self.factor = np.where(is_complex, 2.0, 1.0)  # a conjugate pair counts twice
        # Filtered signals first: column part * channels + channel, channels (u, x, e).
        self.channels = m + n + (p if layout.with_k else 0)
        self.off_u, self.off_x, self.off_e = 0, m, m + n
        start = n * self.channels
        self.off_X, start = start, start + n
        self.off_U, start = start, start + (m if layout.feedthrough else 0)
        self.off_free, start = start, start + (n * layout.n_experiments if layout.with_x0 else 0)
        self.size = start

    def _real_rows(self, alpha: np.ndarray) -> FloatArray:
        """``Re sum_q alpha_q F_q`` as weights on the real parts: (p, r, ...) -> (p, n, ...)."""
        out = np.zeros((alpha.shape[0], self.layout.n, *alpha.shape[2:]))
        scale = self.factor.reshape((1, -1) + (1,) * (alpha.ndim - 2))
        out[:, self.re_part] = scale * alpha.real
        out[:, self.im_part] = -(scale * alpha.imag)[:, self.im_q]
        return out

    def signals(
        self, e: int, u: FloatArray, X: FloatArray, err: FloatArray, n_experiments: int
    ) -> FloatArray:
        """Return the basis rows of experiment ``e``: shape (N_e, Q)."""
        lay = self.layout
        n, m = lay.n, lay.m
        N = u.shape[0]
        phi = np.zeros((N, self.size))
        sources = [u, X] + ([err] if lay.with_k else [])
        _filter_into(phi, self.mu, self.re_part * self.channels, np.hstack(sources))
        phi[:, self.off_X : self.off_X + n] = X
        if lay.feedthrough:
            phi[:, self.off_U : self.off_U + m] = u
        if lay.with_x0:
            powers = self.mu[None, :] ** np.arange(N)[:, None]  # (N, r)
            first = self.off_free + e * n
            phi[:, first + self.re_part] = powers.real
            phi[:, first + self.im_part] = powers.imag[:, self.im_q]
        return phi

    def weights(self, theta: FloatArray, V: np.ndarray, C: FloatArray, K: FloatArray) -> FloatArray:
        """``W_j``: the output sensitivities in terms of the basis, shape (p, Q, P)."""
        lay = self.layout
        n, m, p = lay.n, lay.m, lay.p
        off = lay.offsets
        W = np.zeros((p, self.size, lay.size))
        CV = (C @ V)[:, self.kept]  # (p, r)
        Winv = np.linalg.inv(V)[self.kept]  # (r, n): modal coordinates of a state vector
        unit = self._real_rows(CV[:, :, None] * Winv[None])  # (p, n parts, n): forcing e_i
        WK = Winv @ K  # (r, p): forcing K[:, j]
        through_k = self._real_rows(-CV[:, :, None] * WK[None])  # (p, n parts, p)
        parts = np.arange(n)

        def diagonal(rows: FloatArray, row0: int, width: int, col0: int, stride: int) -> None:
            # W[:, part*channels + row0 + c, col0 + a*stride + c] = rows[:, part, a], c < width
            for c in range(width):
                r_idx = parts * self.channels + row0 + c
                c_idx = col0 + np.arange(rows.shape[2]) * stride + c
                W[:, r_idx[:, None], c_idx[None, :]] = rows

        # B[i, l] (index i m + l): forcing e_i u_l.
        diagonal(unit, self.off_u, m, off["B"], m)
        # C[j', i] (index j' n + i): forcing -K[:, j'] x_i, and x_i directly.
        if lay.with_k:
            diagonal(through_k, self.off_x, n, off["C"], n)
        for j in range(p):
            W[j, self.off_X + np.arange(n), off["C"] + j * n + np.arange(n)] += 1.0
        if lay.feedthrough:  # D[j', l] (index j' m + l): forcing -K[:, j'] u_l, u_l directly
            if lay.with_k:
                diagonal(through_k, self.off_u, m, off["D"], m)
            for j in range(p):
                W[j, self.off_U + np.arange(m), off["D"] + j * m + np.arange(m)] += 1.0
        if lay.with_k:  # K[i, j'] (index i p + j'): forcing e_i e_j'
            diagonal(unit, self.off_e, p, off["K"], p)
        if lay.with_x0:  # x0[i] of experiment e: the free response mu^k
            for e in range(lay.n_experiments):
                rows = self.off_free + e * n + parts
                cols = off["x0"] + e * n + np.arange(n)
                W[:, rows[:, None], cols[None, :]] = unit
        poles = lay.unpack(theta)["poles"]
        for t, (first, block) in enumerate(
            pole_derivatives(poles, lay.pairs, lay.reals, lay.stable)
        ):
            size = block.shape[0]
            modal = Winv[:, first : first + size] @ block  # (r, size): forcing dA x
            values = self._real_rows(CV[:, :, None] * modal[None])  # (p, n parts, size)
            for a in range(size):
                rows_x = parts * self.channels + self.off_x + first + a
                W[:, rows_x, off["poles"] + t] = values[:, :, a]
        return W


def _filter_into(phi: FloatArray, poles: np.ndarray, columns: np.ndarray, h: FloatArray) -> None:
    """Write ``Re, Im F_q[h]`` (``h`` through ``1 / (z - poles_q)``, zero start) into ``phi``.

    The real part of pole ``q`` goes to ``phi[:, columns[q] : columns[q] + c]``, the imaginary
    part (complex poles) to the next ``c`` columns. The blocked scan of
    :mod:`fusevib.core.recursion`, with the block's Toeplitz product done as one matrix
    product over all blocks and channels per pole.
    """
    N, c = h.shape
    blocks = -(-N // BLOCK)
    padded = np.zeros((blocks * BLOCK, c))
    padded[:N] = h
    h_blocks = padded.reshape(blocks, BLOCK, c)
    by_lag = np.ascontiguousarray(h_blocks.transpose(1, 0, 2)).reshape(BLOCK, blocks * c)
    k = np.arange(BLOCK)
    lag = k[:, None] - 1 - k[None, :]
    for q, pole in enumerate(np.asarray(poles, dtype=complex)):
        powers = pole**k
        toeplitz = np.where(lag >= 0, powers[np.clip(lag, 0, None)], 0.0)
        re = (np.ascontiguousarray(toeplitz.real) @ by_lag).reshape(BLOCK, blocks, c)
        complex_pole = pole.imag != 0.0
        im = (
            (np.ascontiguousarray(toeplitz.imag) @ by_lag).reshape(BLOCK, blocks, c)
            if complex_pole
            else None
        )
        if blocks > 1:  # carry the state across blocks: s[b+1] = pole^BLOCK s[b] + end[b]
            last = re[-1] + (1j * im[-1] if im is not None else 0.0)
            ends = pole * last + h_blocks[:, -1]
            starts = first_order_scan(np.array([pole**BLOCK]), ends[:, None, :])[:, 0, :]
            p_re, p_im = powers.real[:, None, None], powers.imag[:, None, None]
            s_re, s_im = starts.real[None], starts.imag[None]
            re += p_re * s_re - p_im * s_im
            if im is not None:
                im += p_re * s_im + p_im * s_re
        first = int(columns[q])
        phi[:, first : first + c] = re.transpose(1, 0, 2).reshape(blocks * BLOCK, c)[:N]
        if im is not None:
            phi[:, first + c : first + 2 * c] = im.transpose(1, 0, 2).reshape(-1, c)[:N]
