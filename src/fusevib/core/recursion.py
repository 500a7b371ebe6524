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

from collections.abc import Sequence

import numpy as np

from fusevib.core.validation import ComplexArray

#: Samples per block: the cost per sample grows with it, the number of levels shrinks with it.
BLOCK = 64


def _toeplitz(lam: ComplexArray, block: int = BLOCK) -> np.ndarray:
    """``T[q, i, l] = lam_q^(i-1-l)`` for ``l < i``, else 0: shape (r, block, block)."""
    k = np.arange(block)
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


def _blocks(values: np.ndarray, block: int = BLOCK) -> tuple[np.ndarray, int]:
    """Zero-pad the time axis to whole blocks: (blocks, block, ...)."""
    n_samples = values.shape[0]
    blocks = -(-n_samples // block)
    padded = np.zeros((blocks * block, *values.shape[1:]), dtype=values.dtype)
    padded[:n_samples] = values
    return padded.reshape(blocks, block, *values.shape[1:]), n_samples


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


#: Samples per block of :func:`filter_shared_into`: the in-block product costs
#: ``2 (SHARED_BLOCK + 2)`` flops per sample, channel and pole part, so a shorter block than
#: :data:`BLOCK` does less work; 16, 32 and 64 ran within the timing noise of one another in
#: the output-error regression (300,000 samples x 60 inputs, 5 modes: 3.4 to 4.0 s).
SHARED_BLOCK = 32


def filter_shared_into(
    poles: ComplexArray,
    u: np.ndarray,
    out_real: Sequence[np.ndarray],
    out_imag: Sequence[np.ndarray | None],
    initial: np.ndarray | None = None,
) -> ComplexArray:
    """Filter the same real signals through every pole, channels first, into given arrays.

    ``xi_q[k+1] = poles_q xi_q[k] + u[:, k]``, ``xi_q[0] = initial[q]`` (zero by default);
    ``Re xi_q`` goes to ``out_real[q]`` and ``Im xi_q`` to ``out_imag[q]``. With the channels
    first, every block of ``SHARED_BLOCK`` samples of every channel is one row of a single
    real matrix product per pole part, ``[u_block, Re s, Im s] [T; p]^T`` (the in-block
    Toeplitz response plus the block start ``s``'s free response), which writes straight into
    the caller's array: no complex array of the full size and no copy.

    Parameters
    ----------
    poles : ndarray, shape (r,)
        One pole per recursion.
    u : ndarray, shape (c, N)
        Real signals fed to every recursion, channels first.
    out_real : sequence of r ndarrays, shape (c, N) each
        Receive ``Re xi_q``. Each must be C-contiguous (a view of rows of a larger array is).
    out_imag : sequence of r ndarrays (c, N) or None
        Receive ``Im xi_q``; ``None`` for a real pole, whose state is real from a real start
        (an imaginary part of ``initial[q]`` is then dropped).
    initial : ndarray, shape (r, c), optional
        ``xi_q[0]`` (complex), e.g. the state a previous chunk of the same record ended in.

    Returns
    -------
    ndarray, shape (r, c), complex
        ``xi_q[N]``: the state after the last sample, to start the next chunk from.
    """
    L = SHARED_BLOCK
    lam = np.asarray(poles, dtype=complex)
    r = lam.size
    c, n_samples = u.shape
    for name, targets in (("out_real", out_real), ("out_imag", out_imag)):
        if len(targets) != r:
            raise ValueError(f"{name}: expected one array per pole ({r}), got {len(targets)}")
        for target in targets:
            if target is not None and target.shape != u.shape:
                raise ValueError(f"{name}: expected shape {u.shape}, got {target.shape}")
            if target is not None and not target.flags.c_contiguous:
                raise ValueError(f"{name}: expected C-contiguous arrays, got a strided view")
    start = np.zeros((r, c), dtype=complex) if initial is None else np.asarray(initial, complex)
    if start.shape != (r, c):
        raise ValueError(f"initial: expected shape {(r, c)}, got {start.shape}")
    if n_samples == 0:
        return start.copy()
    blocks = -(-n_samples // L)
    padded = np.zeros((c, blocks * L))
    padded[:, :n_samples] = u
    rows = padded.reshape(c * blocks, L)  # row (channel, block): that block's samples
    # State right after each block from a zero start, sum_l lam^(L-1-l) u[l], for every pole
    # at once; then the block starts s[b+1] = lam^L s[b] + end[b], scanned one level up.
    weights = lam[:, None] ** (L - 1 - np.arange(L))[None, :]  # (r, L)
    ends = rows @ np.concatenate([weights.real, weights.imag]).T  # (c * blocks, 2 r)
    ends_c = (ends[:, :r] + 1j * ends[:, r:]).reshape(c, blocks, r).transpose(1, 2, 0)
    starts = first_order_scan(lam**L, ends_c, start)  # (blocks, r, c); starts[0] = initial
    augmented = np.empty((c, blocks, L + 2))
    augmented[:, :, :L] = padded.reshape(c, blocks, L)
    flat = augmented.reshape(c * blocks, L + 2)
    T = _toeplitz(lam, L)  # (r, L, L)
    powers = lam[:, None] ** np.arange(L)[None, :]  # (r, L)
    after = np.empty((r, c), dtype=complex)
    for q in range(r):
        augmented[:, :, L] = starts[:, q].real.T
        augmented[:, :, L + 1] = starts[:, q].imag.T
        p_re, p_im = powers[q].real[:, None], powers[q].imag[:, None]
        parts = [(out_real[q], np.concatenate([T[q].real, p_re, -p_im], axis=1))]
        imag_target = out_imag[q]
        if imag_target is not None:
            parts.append((imag_target, np.concatenate([T[q].imag, p_im, p_re], axis=1)))
        last = np.zeros(c, dtype=complex)
        for k, (target, M) in enumerate(parts):
            if blocks * L == n_samples:
                np.matmul(flat, M.T, out=target.reshape(c * blocks, L))
            else:
                target[:] = (flat @ M.T).reshape(c, blocks * L)[:, :n_samples]
            last += target[:, -1] * (1j if k else 1.0)
        after[q] = lam[q] * last + u[:, -1]
    return after


def linear_scan(
    Phi: np.ndarray, forcing: np.ndarray, initial: np.ndarray | None = None
) -> np.ndarray:
    """States of ``x[k+1] = Phi x[k] + forcing[k]``, ``x[0] = initial``, for any square ``Phi``.

    The blocked scan with matrix powers instead of scalar ones: inside a block the response
    from a zero start is one product with the block-Toeplitz matrix of ``Phi^j``; the block
    starts are carried by ``s[b+1] = Phi^BLOCK s[b] + end[b]``. Unlike the modal scan it needs
    no eigen-decomposition, so defective ``Phi`` (repeated poles) are fine. Cost grows with
    ``n^2`` per sample: meant for small ``n`` (filters, up to a few tens of states).

    Parameters
    ----------
    Phi : ndarray, shape (n, n)
        Transition matrix.
    forcing : ndarray, shape (N, n)
        Per-sample input to the states.
    initial : ndarray, shape (n,), optional
        ``x[0]``; zero by default.

    Returns
    -------
    ndarray, shape (N, n)
    """
    n = Phi.shape[0]
    g_blocks, n_samples = _blocks(forcing)  # (blocks, BLOCK, n)
    blocks = g_blocks.shape[0]
    powers = np.empty((BLOCK + 1, n, n))
    powers[0] = np.eye(n)
    for j in range(1, BLOCK + 1):
        powers[j] = Phi @ powers[j - 1]
    # T[i, :, l, :] = Phi^(i-1-l) for l < i.
    T = np.zeros((BLOCK, n, BLOCK, n))
    for i in range(1, BLOCK):
        for lag in range(i):
            T[i, :, lag, :] = powers[i - 1 - lag]
    T2 = T.reshape(BLOCK * n, BLOCK * n)
    local = (T2 @ g_blocks.reshape(blocks, BLOCK * n).T).T.reshape(blocks, BLOCK, n)
    ends = local[:, -1] @ Phi.T + g_blocks[:, -1]  # state right after each block, zero start
    starts = np.empty((blocks, n))
    starts[0] = 0.0 if initial is None else initial
    step = powers[BLOCK]
    for b in range(blocks - 1):
        starts[b + 1] = step @ starts[b] + ends[b]
    # x[b, i] = local[b, i] + Phi^i s[b]
    local += np.einsum("ijk,bk->bij", powers[:BLOCK], starts)
    out: np.ndarray = local.reshape(blocks * BLOCK, n)[:n_samples]
    return out
