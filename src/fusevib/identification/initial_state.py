"""Least-squares initial state of a discrete-time model for a given record."""

from __future__ import annotations

import numpy as np

from fusevib.core.recursion import propagate
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray
from fusevib.identification.linalg import lstsq
from fusevib.identification.simulation import discrete_response, io_arrays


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
    u_arr, y_arr = io_arrays(model, u, y)
    y_zero, _ = discrete_response(model, u_arr)
    n, N = model.n_states, u_arr.shape[0]
    # Free response to each unit initial state: x[k] = A^k e_r, y = C x.
    free = np.empty((N, model.n_outputs, n))
    for r in range(n):
        x = propagate(model.A, np.zeros((N, n)), np.eye(n)[r])
        free[:, :, r] = x @ model.C.T
    regressor = free.reshape(N * model.n_outputs, n)
    target = (y_arr - y_zero).reshape(-1)
    x0 = lstsq(regressor, target)
    return x0
