"""First-order recursions ``xi[k+1] = lambda xi[k] + g[k]`` for many poles at once, in numpy.

Every modal simulation in fusevib reduces to these scalar recursions, one per pole. A plain
Python loop over samples is slow and ``scipy.signal.lfilter`` takes one pole per call and costs
almost a second to import; this blocked scan is written here to do all poles and channels in a
few matrix products:

- inside a block of ``L`` samples, from a zero start, ``xi[i] = sum_{l < i} lambda^(i-1-l) g[l]``
  is a product with the ``L x L`` lower-triangular Toeplitz matrix of powers of ``lambda``;
- the block-start states are carried across blocks by ``s[b+1] = lambda^L s[b] + xi_end[b]``
  (one short loop over blocks), and each block adds ``lambda^i s[b]``.

Only powers up to ``lambda^L`` appear, so the result is exact to rounding for any ``|lambda| <= 1``
(and for mildly unstable poles over short records).
"""

from __future__ import annotations

import numpy as np

from fusevib.core.validation import ComplexArray

#: Samples per block: the cost per sample grows with it, the loop over blocks shrinks with it.
BLOCK = 64


def _toeplitz(lam: ComplexArray) -> np.ndarray:
    """``T[q, i, l] = lam_q^(i-1-l)`` for ``l < i``, else 0: shape (r, BLOCK, BLOCK)."""
    k = np.arange(BLOCK)
    powers = lam[:, None] ** k[None, :]
    lag = k[:, None] - 1 - k[None, :]
    return np.where(lag[None] >= 0, powers[:, np.clip(lag, 0, None)], 0.0)


def _matmul(T: np.ndarray, g: np.ndarray) -> np.ndarray:
    """``T @ g`` without promoting a real ``g`` to complex (half the flops)."""
    product: np.ndarray = (
        (T.real @ g) + 1j * (T.imag @ g) if np.iscomplexobj(T) and not np.iscomplexobj(g) else T @ g
    )
    return product


def _carry(
    lam: ComplexArray, local: np.ndarray, g_end: np.ndarray, initial: np.ndarray | None
) -> np.ndarray:
    """Add each block's start state: ``xi[b, i] = local[b, i] + lam^i s[b]``."""
    blocks, _, r, c = local.shape
    ends = lam[None, :, None] * local[:, -1] + g_end  # state right after each block
    starts = np.empty((blocks, r, c), dtype=local.dtype)
    starts[0] = 0.0 if initial is None else np.reshape(initial, (r, -1))
    step = (lam**BLOCK)[:, None]
    for b in range(blocks - 1):
        starts[b + 1] = step * starts[b] + ends[b]
    powers = lam[None, :] ** np.arange(BLOCK)[:, None]  # (BLOCK, r)
    local += powers[None, :, :, None] * starts[:, None]
    return local


def _blocked(values: np.ndarray) -> tuple[np.ndarray, int]:
    n_samples = values.shape[0]
    blocks = -(-n_samples // BLOCK)
    padded = np.zeros((blocks * BLOCK, *values.shape[1:]), dtype=values.dtype)
    padded[:n_samples] = values
    return padded.reshape(blocks, BLOCK, *values.shape[1:]), n_samples


def first_order_scan(
    poles: ComplexArray, forcing: np.ndarray, initial: np.ndarray | None = None
) -> np.ndarray:
    """Run ``xi[k+1] = poles * xi[k] + forcing[k]`` with ``xi[0] = initial``.

    Parameters
    ----------
    poles : ndarray, shape (r,)
        One pole per recursion (real or complex).
    forcing : ndarray, shape (N, r) or (N, r, c)
        Input of each recursion at each sample; ``c`` channels share each pole.
    initial : ndarray, shape (r,) or (r, c), optional
        ``xi[0]``; zero by default.

    Returns
    -------
    ndarray, shape like ``forcing``
        ``xi[0] .. xi[N-1]``; complex when the poles or the forcing are.
    """
    lam = np.asarray(poles)
    squeeze = forcing.ndim == 2
    g = forcing[:, :, None] if squeeze else forcing
    g_blocks, n_samples = _blocked(g)
    T = _toeplitz(lam)
    dtype = np.result_type(lam, g, np.float64)
    local = np.empty(g_blocks.shape, dtype=dtype)
    for q in range(lam.size):
        local[:, :, q, :] = _matmul(T[q], g_blocks[:, :, q, :])
    xi = _carry(lam, local, g_blocks[:, -1], initial)
    out = xi.reshape(-1, *g.shape[1:])[:n_samples]
    return out[:, :, 0] if squeeze else out


def filter_shared(poles: ComplexArray, u: np.ndarray) -> np.ndarray:
    """The same signals through every pole: ``xi_q[k+1] = poles_q xi_q[k] + u[k]``, ``xi[0] = 0``.

    Parameters
    ----------
    poles : ndarray, shape (r,)
        One pole per recursion.
    u : ndarray, shape (N, c)
        Signals fed to every recursion.

    Returns
    -------
    ndarray, shape (N, r, c)
        All poles in one matrix product per block row.
    """
    lam = np.asarray(poles)
    u_blocks, n_samples = _blocked(u)  # (blocks, BLOCK, c)
    blocks, _, c = u_blocks.shape
    r = lam.size
    T = _toeplitz(lam).reshape(r * BLOCK, BLOCK)
    columns = u_blocks.transpose(1, 0, 2).reshape(BLOCK, blocks * c)
    local = _matmul(T, columns).reshape(r, BLOCK, blocks, c).transpose(2, 1, 0, 3)
    g_end = np.broadcast_to(u_blocks[:, -1][:, None, :], (blocks, r, c))
    xi = _carry(lam, np.ascontiguousarray(local), g_end, None)
    return xi.reshape(blocks * BLOCK, r, c)[:n_samples]
