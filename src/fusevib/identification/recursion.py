"""First-order recursions ``xi[k+1] = lambda xi[k] + g[k]`` for many poles at once, in numpy.

Every modal simulation in fusevib reduces to these scalar recursions, one per pole. A plain
Python loop over samples is slow and ``scipy.signal.lfilter`` takes one pole per call and costs
almost a second to import; this blocked scan is written here to do all poles and channels in a
few matrix products:

- inside a block of ``L`` samples, from a zero start, ``xi[i] = sum_{l < i} lambda^(i-1-l) g[l]``
  is a product with the ``L x L`` lower-triangular Toeplitz matrix of powers of ``lambda``;
- the block-start states obey the same recursion one level up,
  ``s[b+1] = lambda^L s[b] + xi_end[b]``, which is scanned the same way (recursively, so a
  record of ``N`` samples takes ``log_L N`` levels); each block then adds ``lambda^i s[b]``.

Only powers up to ``lambda^L`` appear, so the result is exact to rounding for any ``|lambda| <= 1``
(and for mildly unstable poles over short records).
"""

from __future__ import annotations

import numpy as np

from fusevib.core.validation import ComplexArray

#: Samples per block: the cost per sample grows with it, the number of levels shrinks with it.
BLOCK = 64


def _toeplitz(lam: ComplexArray) -> np.ndarray:
    """``T[q, i, l] = lam_q^(i-1-l)`` for ``l < i``, else 0: shape (r, BLOCK, BLOCK)."""
    k = np.arange(BLOCK)
    powers = lam[:, None] ** k[None, :]
    lag = k[:, None] - 1 - k[None, :]
    toeplitz: np.ndarray = np.where(lag[None] >= 0, powers[:, np.clip(lag, 0, None)], 0.0)
    return toeplitz


def _matmul(T: np.ndarray, g: np.ndarray) -> np.ndarray:
    """``T @ g`` without promoting a real ``g`` to complex (half the flops)."""
    if not (np.iscomplexobj(T) and not np.iscomplexobj(g)):
        product: np.ndarray = T @ g
        return product
    real = np.ascontiguousarray(T.real) @ g
    out = np.empty(real.shape, dtype=complex)
    out.real = real
    out.imag = np.ascontiguousarray(T.imag) @ g
    return out


def _finish(
    lam: ComplexArray,
    local: np.ndarray,
    last_forcing: np.ndarray,
    initial: np.ndarray | None,
    n_samples: int,
) -> np.ndarray:
    """Add the block-start states to ``local`` (r, BLOCK, blocks, c); return (N, r, c).

    ``local`` holds each block's response from a zero start; ``last_forcing`` (r, blocks, c)
    is the forcing at each block's last sample.
    """
    r, _, blocks, c = local.shape
    if blocks == 1:  # one block: its start is the initial state
        starts = None if initial is None else np.reshape(initial, (1, r, c))
    else:
        # State right after block b from a zero start; then s[b+1] = lam^BLOCK s[b] + ends[b].
        ends = lam[:, None, None] * local[:, -1] + last_forcing
        starts = first_order_scan(
            lam**BLOCK,
            ends.transpose(1, 0, 2),
            None if initial is None else np.reshape(initial, (r, c)),
        )  # (blocks, r, c), starts[0] = initial
    if starts is not None:
        powers = lam[:, None] ** np.arange(BLOCK)[None, :]  # (r, BLOCK)
        local = local + powers[:, :, None, None] * starts.transpose(1, 0, 2)[:, None, :, :]
    out: np.ndarray = local.transpose(2, 1, 0, 3).reshape(blocks * BLOCK, r, c)[:n_samples]
    return out


def _blocks(values: np.ndarray) -> tuple[np.ndarray, int]:
    """Zero-pad the time axis to whole blocks: (blocks, BLOCK, ...)."""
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
    r, c = g.shape[1], g.shape[2]
    g_blocks, n_samples = _blocks(g)  # (blocks, BLOCK, r, c)
    blocks = g_blocks.shape[0]
    columns = np.ascontiguousarray(g_blocks.transpose(2, 1, 0, 3)).reshape(r, BLOCK, blocks * c)
    local = _matmul(_toeplitz(lam), columns).reshape(r, BLOCK, blocks, c)
    start = None if initial is None else np.reshape(initial, (r, c))
    out = _finish(lam, local, columns.reshape(r, BLOCK, blocks, c)[:, -1], start, n_samples)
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
    r, c = lam.size, u.shape[1]
    u_blocks, n_samples = _blocks(u)  # (blocks, BLOCK, c)
    blocks = u_blocks.shape[0]
    columns = np.ascontiguousarray(u_blocks.transpose(1, 0, 2)).reshape(BLOCK, blocks * c)
    T = _toeplitz(lam).reshape(r * BLOCK, BLOCK)
    local = _matmul(T, columns).reshape(r, BLOCK, blocks, c)
    last = np.broadcast_to(u_blocks[:, -1][None], (r, blocks, c))
    return _finish(lam, local, last, None, n_samples)
