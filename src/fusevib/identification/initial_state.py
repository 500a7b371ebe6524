"""Least-squares initial state of a discrete-time model for a given record.

The simulated output is linear in the initial state: ``yhat(x0) = y_zero + F x0``, with
``y_zero`` the response from rest and ``F[k] = C A^k`` the free response
(:func:`free_response`). The ``x0`` that minimises ``||y - yhat(x0)||`` is a least-squares
problem in ``n`` unknowns, and the fitted output follows from the same two pieces without a
second simulation (:func:`fit_initial_state`).
"""

from __future__ import annotations

import math

import numpy as np

from fusevib.core.propagation import MODAL_CONDITION_LIMIT
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray
from fusevib.identification.linalg import lstsq
from fusevib.identification.simulation import discrete_response, io_arrays

#: Samples per block of :func:`free_response`: ``C A^k`` by recursion up to it, then one
#: matrix product per block (``C A^(j b + i) = (C A^i) (A^b)^j``).
FREE_BLOCK = 1024


def free_response(A: FloatArray, C: FloatArray, n_samples: int) -> FloatArray:
    """Return ``C A^k`` for ``k = 0 .. n_samples - 1``: the outputs from each unit initial state.

    The first block by the recursion ``C A^(k+1) = (C A^k) A``, the others as one product each
    with the block's power of ``A``: ``n_samples p n^2`` multiply-adds, instead of ``n``
    simulations of ``n_samples`` samples.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Discrete-time state matrix.
    C : ndarray, shape (p, n)
        Output matrix.
    n_samples : int
        Samples of the response.

    Returns
    -------
    ndarray, shape (n_samples, p, n)
        ``[k, j, r]``: output ``j`` at sample ``k`` from ``x0 = e_r``.
    """
    n, p = A.shape[0], C.shape[0]
    out = np.empty((n_samples, p, n))
    block = min(FREE_BLOCK, n_samples)
    row = np.array(C, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):  # an unstable model grows, as it does
        for k in range(block):
            out[k] = row
            row = row @ A
        if n_samples > block:
            step = np.linalg.matrix_power(A, block)
            power = step
            head = out[:block].reshape(block * p, n)
            for start in range(block, n_samples, block):
                stop = min(start + block, n_samples)
                count = stop - start
                out[start:stop] = (head[: count * p] @ power).reshape(count, p, n)
                power = power @ step
    return out


def fit_initial_state(
    model: StateSpaceModel, u: ArrayInput, y: ArrayInput
) -> tuple[FloatArray, FloatArray]:
    """Return the least-squares initial state and the output simulated from it.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    u : array_like, shape (n_samples, n_inputs)
        Inputs.
    y : array_like, shape (n_samples, n_outputs)
        Measured outputs.

    Returns
    -------
    x0 : ndarray, shape (n_states,)
        The ``x0`` that minimises ``||y - yhat(x0)||``.
    y_hat : ndarray, shape (n_samples, n_outputs)
        ``yhat(x0)``: the response from rest plus the free response from ``x0``.
    """
    u_arr, y_arr = io_arrays(model, u, y)
    y_zero, _ = discrete_response(model, u_arr)
    N, p, n = u_arr.shape[0], model.n_outputs, model.n_states
    if n == 0:
        return np.zeros(0), y_zero
    K = decay_samples(model.A, N)  # past K samples the free response is below round-off
    free = free_response(model.A, model.C, K)
    # The rank cut-off of the least squares over all N p rows, as numpy sets it: fewer rows
    # must not resolve directions the whole record would call zero.
    cutoff = np.finfo(float).eps * max(N * p, n)
    x0 = lstsq(free.reshape(K * p, n), (y_arr[:K] - y_zero[:K]).reshape(-1), rcond=cutoff)
    y_hat: FloatArray = y_zero.copy()
    y_hat[:K] += free @ x0
    return x0, y_hat


#: The free response is dropped once its bound falls below this fraction of its start.
NEGLIGIBLE = 1e-18


def decay_samples(A: FloatArray, n_samples: int) -> int:
    """Return how many samples of ``C A^k`` an initial-state fit needs (at most ``n_samples``).

    With ``A = V Lambda V^-1``, ``||A^k|| <= cond(V) rho^k`` (``rho`` the spectral radius). Past
    the ``k`` where that bound is below :data:`NEGLIGIBLE` the free response's rows are zero to
    round-off: they add nothing to the least squares of ``x0`` or to the fitted output, so a
    long stable record needs only its first few thousand samples. A marginal, unstable or
    nearly defective ``A`` (``cond(V)`` above ``MODAL_CONDITION_LIMIT``) uses every sample.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Discrete-time state matrix.
    n_samples : int
        Samples in the record.

    Returns
    -------
    int
        Samples from the start whose free response is above :data:`NEGLIGIBLE` (at most
        ``n_samples``).
    """
    with np.errstate(all="ignore"):
        eigenvalues, V = np.linalg.eig(A)
        rho = float(np.max(np.abs(eigenvalues)))
        spread = float(np.linalg.cond(V))
    if not (np.isfinite(spread) and spread < MODAL_CONDITION_LIMIT and rho < 1.0):
        return n_samples
    if rho == 0.0:
        return min(n_samples, int(A.shape[0]))  # nilpotent with independent eigenvectors: A^n = 0
    needed = math.ceil(math.log(NEGLIGIBLE / spread) / math.log(rho)) + 1
    return min(n_samples, needed)


def estimate_initial_state(model: StateSpaceModel, u: ArrayInput, y: ArrayInput) -> FloatArray:
    """Estimate the ``x0`` that minimises the simulation error ``||y - yhat(x0)||`` (linear least squares).

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    u : array_like, shape (n_samples, n_inputs)
        Inputs.
    y : array_like, shape (n_samples, n_outputs)
        Measured outputs.

    Returns
    -------
    ndarray, shape (n_states,)
    """
    return fit_initial_state(model, u, y)[0]
