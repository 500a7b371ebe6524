"""The Stein-assembled Gram of filtered inputs against the direct sum of products."""

import numpy as np
import pytest

from fusevib.identification.filtered_gram import STEIN_MARGIN, FilteredGram
from fusevib.identification.least_squares import ModalFilters


def _modal_A(poles: list[complex]) -> np.ndarray:
    """A real block-diagonal state matrix with the given poles (a complex one brings its pair)."""
    blocks = []
    for lam in poles:
        if abs(np.imag(lam)) > 0:
            a, b = np.real(lam), np.imag(lam)
            blocks.append(np.array([[a, -b], [b, a]]))
        else:
            blocks.append(np.array([[np.real(lam)]]))
    n = sum(b.shape[0] for b in blocks)
    A = np.zeros((n, n))
    i = 0
    for b in blocks:
        A[i : i + b.shape[0], i : i + b.shape[0]] = b
        i += b.shape[0]
    return A


def _direct_and_stein(poles, lengths, chunk, rng, coloured=False):
    A = _modal_A(poles)
    C = rng.standard_normal((2, A.shape[0]))
    filters = ModalFilters.from_matrices(A, C)
    m, n_exp = 3, len(lengths)
    m_ext = m + n_exp
    n_sig = filters.poles.size
    distinct = filters.poles[~filters.imaginary].astype(complex)
    gram = FilteredGram(filters, m, m_ext)
    direct = np.zeros((n_sig * m_ext, n_sig * m_ext))
    UU = np.zeros((m, m))
    for e, n_samples in enumerate(lengths):
        u_all = rng.standard_normal((n_samples, m))
        if coloured:  # a low-pass input: its filtered versions are strongly correlated
            u_all = np.cumsum(u_all, axis=0) * 0.05
            u_all -= u_all.mean(axis=0)
        carry = None
        for start in range(0, n_samples, chunk):
            ue = u_all[start : start + chunk]
            S = np.zeros((n_sig, m_ext, ue.shape[0]))
            carry = filters.signals(ue, S[:, :m], carry)
            S[:, m + e] = filters.free_response(ue.shape[0], offset=start)
            flat = S.reshape(-1, ue.shape[0])
            gram.add(flat, ue)
            direct += flat @ flat.T
            UU += ue.T @ ue
        first = np.zeros((distinct.size, m_ext), dtype=complex)
        last = np.zeros((distinct.size, m_ext), dtype=complex)
        last[:, :m] = carry
        first[:, m + e] = 1.0
        last[:, m + e] = distinct**n_samples
        gram.add_record(first, last)
    return direct, gram.gram(UU), gram


@pytest.mark.parametrize("coloured", [False, True])
def test_stein_gram_equals_the_direct_sum(coloured):
    rng = np.random.default_rng(3)
    poles = [
        0.95 * np.exp(0.3j),  # lightly damped pair: its own conjugate block is summed directly
        0.7 * np.exp(1.9j),
        0.6,
        -0.4,
        0.0,  # a pole at zero (a pure delay)
        0.999 * np.exp(0.05j),
    ]
    direct, stein, gram = _direct_and_stein(poles, (3000, 1700), 1000, rng, coloured)
    assert 0 < len(gram.direct) < len(poles) * (len(poles) + 1) // 2  # both routes are used
    scale = np.sqrt(np.outer(np.diag(direct), np.diag(direct)))
    # Each entry to rounding, relative to the geometric mean of its two diagonal entries
    # (its Cauchy-Schwarz bound): the direct sum's own error is ~1e-16 sqrt(N) of that.
    assert np.max(np.abs(stein - direct) / scale) < 1e-12


def test_every_pair_near_the_unit_circle_is_summed_directly():
    rng = np.random.default_rng(4)
    poles = [0.9999 * np.exp(0.01j), 0.9998 * np.exp(0.012j), 0.99995]
    direct, stein, gram = _direct_and_stein(poles, (2500,), 700, rng)
    assert len(gram.direct) == 6
    scale = np.sqrt(np.outer(np.diag(direct), np.diag(direct)))
    assert np.max(np.abs(stein - direct) / scale) < 1e-14  # the same products, summed in blocks
    lam = gram.poles
    for q, r in gram.direct:
        closest = min(abs(1 - lam[q] * lam[r]), abs(1 - lam[q] * np.conj(lam[r])))
        assert closest < STEIN_MARGIN
