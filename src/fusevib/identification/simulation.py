"""Fast simulation and k-step-ahead prediction of discrete-time state-space models.

The state recursion ``x[k+1] = A x[k] + g[k]`` is run in the modal coordinates of ``A``
(``A = V diag(lambda) V^-1``), where it splits into ``n`` first-order recursions run by a
blocked scan in matrix products (:mod:`fusevib.core.recursion`). This is tens of
times faster than a Python loop over samples (``scipy.signal.dlsim``) and exact to rounding.
A defective or nearly defective ``A`` falls back to the matrix-power scan
(:func:`fusevib.core.propagation.propagate`).
"""

from __future__ import annotations

import numpy as np

from fusevib.core.discrete import _discrete, discrete_response
from fusevib.core.exceptions import ValidationError
from fusevib.core.propagation import propagate
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array, as_vector

__all__ = ["chunked_outputs", "discrete_response", "io_arrays", "predict_model"]

#: Samples per piece of :func:`chunked_outputs`.
OUTPUT_CHUNK = 2**16


def chunked_outputs(model: StateSpaceModel, u: FloatArray, x0: FloatArray | None) -> FloatArray:
    """Simulate the outputs of a long record a piece at a time (the state carried across).

    :func:`discrete_response` of the whole record holds several state-sized temporaries
    (modal, complex) for every sample at once; here only one piece's are alive, so memory is
    that of ``u`` and the outputs.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    u : ndarray, shape (n_samples, n_inputs)
        Inputs.
    x0 : ndarray, shape (n_states,), optional
        Initial state; zero by default.

    Returns
    -------
    ndarray, shape (n_samples, n_outputs)
    """
    y = np.empty((u.shape[0], model.n_outputs))
    state = x0
    for start in range(0, u.shape[0], OUTPUT_CHUNK):
        piece = u[start : start + OUTPUT_CHUNK]
        y[start : start + piece.shape[0]], x = discrete_response(model, piece, state)
        state = model.A @ x[-1] + model.B @ piece[-1]
    return y


def io_arrays(
    model: StateSpaceModel, u: ArrayInput, y: ArrayInput
) -> tuple[FloatArray, FloatArray]:
    """``u`` and ``y`` checked against the model's channels and against each other's length."""
    u_arr = as_signal_array(u, "u", n_channels=model.n_inputs)
    y_arr = as_signal_array(y, "y", n_channels=model.n_outputs)
    if y_arr.shape[0] != u_arr.shape[0]:
        raise ValidationError(
            f"y: expected {u_arr.shape[0]} samples like u, got {y_arr.shape[0]} samples"
        )
    return u_arr, y_arr


def predict_model(
    model: StateSpaceModel,
    u: ArrayInput,
    y: ArrayInput,
    steps: int,
    x0: ArrayInput | None = None,
) -> FloatArray:
    """``steps``-ahead prediction of the outputs with the innovation-form predictor.

    ``yhat[t]`` uses inputs up to ``t`` and measured outputs up to ``t - steps``. With
    ``steps = 1`` this is the Kalman one-step predictor
    ``x[k+1] = (A - K C) x[k] + (B - K D) u[k] + K y[k]``; for larger ``steps`` the predicted
    state is propagated ``steps - 1`` samples further by the model alone. A model without ``K``
    has no predictor: its prediction is its simulation.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    u : array_like, shape (n_samples, n_inputs)
        Inputs.
    y : array_like, shape (n_samples, n_outputs)
        Measured outputs.
    steps : int
        Prediction horizon in samples, at least 1.
    x0 : array_like, shape (n_states,), optional
        Initial state of both the simulation and the predictor.

    Returns
    -------
    ndarray, shape (n_samples, n_outputs)
    """
    _discrete(model)
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise ValidationError(f"steps: expected an integer >= 1, got {steps!r}")
    u_arr, y_arr = io_arrays(model, u, y)
    y_sim, x_sim = discrete_response(model, u_arr, x0)
    if model.K is None:
        return y_sim
    A, B, C, D, K = model.A, model.B, model.C, model.D, model.K
    start = None if x0 is None else as_vector(x0, "x0", length=model.n_states)
    x_pred = propagate(A - K @ C, u_arr @ (B - K @ D).T + y_arr @ K.T, start)
    # yhat[t] = y_sim[t] + C A^(steps-1) (x_pred[t-steps+1] - x_sim[t-steps+1]).
    lag = steps - 1
    gain = C @ np.linalg.matrix_power(A, lag)
    correction = (x_pred - x_sim) @ gain.T
    y_hat = y_sim.copy()
    y_hat[lag:] += correction[: y_hat.shape[0] - lag]
    return y_hat
