"""The Gram of modally filtered inputs, from their cross-products with the inputs (Stein).

The output-error regression of :mod:`fusevib.identification.least_squares` needs the Gram
``P = sum_k s[k] s[k]^T`` of the inputs filtered by every mode of ``A``: ``n`` real signals per
input, so ``O(N (n m)^2)`` flops, which dominates a long record with many inputs
(``N = 10^6``, ``n = 10``, ``m = 60``: 8e11 flops). Each filter is a first-order recursion
``a[k+1] = alpha a[k] + u[k]``, and two of them, ``a`` (pole ``alpha``) and ``b`` (pole
``beta``), fed the same inputs satisfy, summed over a record of ``N`` samples,

    (1 - alpha beta) sum_k a[k] b[k]^T
        = alpha sum_k a[k] u[k]^T + beta sum_k u[k] b[k]^T + sum_k u[k] u[k]^T
          + a[0] b[0]^T - a[N] b[N]^T,

a discrete Stein (Lyapunov) identity: shift the sum by one sample and substitute the
recursion. So the ``m x m`` block of every pair of modes follows from the cross-products
``sum a u^T`` (``O(N n m^2)`` flops, ``n`` times fewer), the input Gram and the filter states at
the record's two ends. The identity is exact; in floating point it divides by
``1 - alpha beta``, which is small when both poles are near ``1`` or when ``b`` is the
conjugate of a lightly damped ``a``. Pairs with ``|1 - alpha beta|`` below :data:`STEIN_MARGIN`
(for either the pole or its conjugate) are summed directly instead, so no block loses more
than a factor ``1 / STEIN_MARGIN`` in relative accuracy over the direct sum.

For a complex pole the regressors are the real and imaginary parts of ``a``; with
``S = sum a b^T`` and ``T = sum a conj(b)^T``, ``sum Re a Re b^T = Re(S + T) / 2``,
``sum Re a Im b^T = Im(S - T) / 2``, ``sum Im a Re b^T = Im(S + T) / 2`` and
``sum Im a Im b^T = Re(T - S) / 2``.

No library offers this structured Gram, which is why it is written here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from fusevib.core.validation import ComplexArray, FloatArray

if TYPE_CHECKING:
    from fusevib.identification.least_squares import ModalFilters

#: Pairs of modes with ``|1 - alpha beta| < STEIN_MARGIN`` (for ``beta`` a pole or its
#: conjugate) have their block summed directly; the others come from the Stein identity,
#: whose relative error is at most ``1 / STEIN_MARGIN`` times that of the direct sum.
STEIN_MARGIN = 0.05


class FilteredGram:
    """Accumulate ``P = sum s s^T`` of filtered signals a chunk at a time, mostly by Stein.

    Parameters
    ----------
    filters : ModalFilters
        The modes; signal ``s`` of :attr:`ModalFilters.poles` is one real regressor per input.
    n_inputs : int
        Inputs ``m`` that drive the filters.
    n_columns : int
        Columns per signal, ``m`` plus one per experiment whose initial state is estimated
        (those columns carry the free response ``lambda^k`` and no input).
    n_outputs : int, default 0
        Outputs ``p`` whose cross-products with the signals, :attr:`SY`, are summed too.
    """

    def __init__(
        self, filters: ModalFilters, n_inputs: int, n_columns: int, n_outputs: int = 0
    ) -> None:
        self.m, self.m_ext = n_inputs, n_columns
        self.slots = filters.slots  # signal of each pole's real part
        self.poles: ComplexArray = filters.poles[self.slots].astype(complex)
        self.has_imag = filters.has_imag
        self.n_signals = filters.poles.size
        lam = self.poles
        near = np.minimum(
            np.abs(1.0 - lam[:, None] * lam[None, :]),
            np.abs(1.0 - lam[:, None] * np.conj(lam)[None, :]),
        )
        #: Pairs ``(q, r)``, ``q <= r``, summed directly.
        self.direct: list[tuple[int, int]] = [
            (q, r) for q in range(lam.size) for r in range(q, lam.size) if near[q, r] < STEIN_MARGIN
        ]
        self._blocks: dict[tuple[int, int], FloatArray] = {}
        #: ``sum s [u, y]^T``: the signals' cross-products with the inputs, then the outputs.
        self.SZ: FloatArray = np.zeros((self.n_signals * n_columns, n_inputs + n_outputs))
        self._ends: list[tuple[ComplexArray, ComplexArray]] = []

    def _columns(self, q: int) -> slice:
        width = 2 if self.has_imag[q] else 1
        start = int(self.slots[q]) * self.m_ext
        return slice(start, start + width * self.m_ext)

    @property
    def SU(self) -> FloatArray:
        """``sum s u^T``, shape (n_signals * n_columns, n_inputs)."""
        return self.SZ[:, : self.m]

    @property
    def SY(self) -> FloatArray:
        """``sum s y^T``, shape (n_signals * n_columns, n_outputs)."""
        return self.SZ[:, self.m :]

    def add(self, signals: FloatArray, z: FloatArray) -> None:
        """Add one chunk of filtered signals, the inputs that drove them and the outputs.

        Parameters
        ----------
        signals : ndarray, shape (n_signals * n_columns, n_samples)
            Filtered signals, channels first: row ``s * n_columns + i`` for signal ``s`` and
            column ``i``.
        z : ndarray, shape (n_samples, n_inputs + n_outputs)
            The inputs of the same samples, then the outputs: one product serves both (a
            product with the few outputs alone is nearly as slow as with every input).
        """
        self.SZ += signals @ z
        for q, r in self.direct:
            block = signals[self._columns(q)] @ signals[self._columns(r)].T
            if (q, r) in self._blocks:
                self._blocks[q, r] += block
            else:
                self._blocks[q, r] = block

    def add_record(self, start: ComplexArray, end: ComplexArray) -> None:
        """Record one experiment's filter states at its first sample and after its last.

        Parameters
        ----------
        start, end : ndarray of complex, shape (n_poles, n_columns)
            ``a_q[0]`` and ``a_q[N]`` for each distinct pole ``q`` (one per real pole and per
            complex pair) and each column.
        """
        self._ends.append((start, end))

    def gram(self, UU: FloatArray) -> FloatArray:
        """Assemble ``P``, shape (n_signals * n_columns, n_signals * n_columns).

        Parameters
        ----------
        UU : ndarray, shape (n_inputs, n_inputs)
            ``sum u u^T`` over every sample of every experiment.
        """
        m, me, lam = self.m, self.m_ext, self.poles
        SU4 = self.SU.reshape(self.n_signals, me, m)
        Q = np.zeros((lam.size, me, me), dtype=complex)  # sum a u_ext^T
        for q, slot in enumerate(self.slots):
            Q[q, :, :m] = SU4[slot] + (1j * SU4[slot + 1] if self.has_imag[q] else 0.0)
        R = np.zeros((me, me))
        R[:m, :m] = UU
        P4 = np.zeros((self.n_signals, me, self.n_signals, me))
        for q in range(lam.size):
            for r in range(q, lam.size):
                rows = [int(self.slots[q])] + ([int(self.slots[q]) + 1] if self.has_imag[q] else [])
                cols = [int(self.slots[r])] + ([int(self.slots[r]) + 1] if self.has_imag[r] else [])
                if (q, r) in self.direct:
                    block = self._blocks.get((q, r), np.zeros((len(rows) * me, len(cols) * me)))
                    parts = block.reshape(len(rows), me, len(cols), me)
                    for i, s in enumerate(rows):
                        for j, t in enumerate(cols):
                            P4[s, :, t, :] = parts[i, :, j, :]
                else:
                    S = self._stein(lam[q], lam[r], Q[q], Q[r], R, q, r, conjugate=False)
                    T = self._stein(lam[q], np.conj(lam[r]), Q[q], np.conj(Q[r]), R, q, r, True)
                    P4[rows[0], :, cols[0], :] = 0.5 * (S + T).real
                    if len(cols) == 2:
                        P4[rows[0], :, cols[1], :] = 0.5 * (S - T).imag
                    if len(rows) == 2:
                        P4[rows[1], :, cols[0], :] = 0.5 * (S + T).imag
                        if len(cols) == 2:
                            P4[rows[1], :, cols[1], :] = 0.5 * (T - S).real
                for s in rows:
                    for t in cols:
                        P4[t, :, s, :] = P4[s, :, t, :].T
        size = self.n_signals * me
        P: FloatArray = P4.reshape(size, size)
        return P

    def _stein(
        self,
        alpha: complex,
        beta: complex,
        Qa: ComplexArray,
        Qb: ComplexArray,
        R: FloatArray,
        q: int,
        r: int,
        conjugate: bool,
    ) -> ComplexArray:
        """``sum a b^T`` from the identity (``b`` the conjugate filter of ``r`` if asked)."""
        boundary = np.zeros(Qa.shape, dtype=complex)
        for start, end in self._ends:
            b0 = np.conj(start[r]) if conjugate else start[r]
            bN = np.conj(end[r]) if conjugate else end[r]
            boundary += np.outer(start[q], b0) - np.outer(end[q], bN)
        total: ComplexArray = (alpha * Qa + beta * Qb.T + R + boundary) / (1.0 - alpha * beta)
        return total
