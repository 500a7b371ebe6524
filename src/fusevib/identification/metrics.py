"""Goodness of fit, as MATLAB's ``compare``: NRMSE fit in percent, per output.

``fit = 100 (1 - ||y - yhat|| / ||y - mean(y)||)``: 100 % is a perfect match, 0 % is no
better than the output's mean, and it is negative when worse.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array, as_vector
from fusevib.identification.initial_state import estimate_initial_state, fit_initial_state
from fusevib.identification.simulation import discrete_response, io_arrays, predict_model


def fit_percent(y: ArrayInput, y_hat: ArrayInput) -> FloatArray:
    """NRMSE fit (%) of each column of ``y_hat`` against ``y``.

    Parameters
    ----------
    y, y_hat : array_like, shape (n_samples, n_outputs)
        Measured and modelled outputs.

    Returns
    -------
    ndarray, shape (n_outputs,)
        ``-inf`` is never returned: a constant measured output raises instead.
    """
    y_arr = as_signal_array(y, "y")
    y_hat_arr = as_signal_array(y_hat, "y_hat", n_channels=y_arr.shape[1])
    if y_hat_arr.shape[0] != y_arr.shape[0]:
        raise ValidationError(
            f"y_hat: expected {y_arr.shape[0]} samples like y, got {y_hat_arr.shape[0]}"
        )
    spread = np.linalg.norm(y_arr - y_arr.mean(axis=0), axis=0)
    if np.any(spread == 0.0):
        column = int(np.flatnonzero(spread == 0.0)[0])
        raise ValidationError(f"y: output column {column} is constant; its fit is undefined")
    fit: FloatArray = 100.0 * (1.0 - np.linalg.norm(y_arr - y_hat_arr, axis=0) / spread)
    return fit


@dataclass(frozen=True)
class Comparison:
    """Result of :func:`compare`.

    Attributes
    ----------
    fit_percent : dict of str to float
        NRMSE fit (%) per output name.
    y_hat : ndarray, shape (n_samples, n_outputs)
        Simulated (or predicted) outputs.
    x0 : ndarray, shape (n_states,)
        Initial state used.
    steps : int or None
        Prediction horizon (samples); ``None`` for simulation.
    """

    fit_percent: dict[str, float]
    y_hat: FloatArray
    x0: FloatArray
    steps: int | None


def compare(
    model: StateSpaceModel,
    u: ArrayInput,
    y: ArrayInput,
    *,
    steps: int | None = None,
    x0: ArrayInput | None = None,
    estimate_x0: bool = False,
) -> Comparison:
    """Compare a model's simulation (or ``steps``-ahead prediction) with measured outputs.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    u : array_like, shape (n_samples, n_inputs)
        Inputs.
    y : array_like, shape (n_samples, n_outputs)
        Measured outputs.
    steps : int, optional
        Prediction horizon in samples (needs ``model.K``); ``None`` simulates.
    x0 : array_like, shape (n_states,), optional
        Initial state; zero by default.
    estimate_x0 : bool, default False
        Estimate the initial state by least squares on this record (overrides ``x0``).
    """
    u_arr, y_arr = io_arrays(model, u, y)
    if steps is not None and model.K is None:
        raise ValidationError(
            "steps: k-step prediction needs a model with an innovation gain K; this one has none"
        )
    if estimate_x0 and steps is None:  # x0 and the simulation from it, from the same pieces
        start, y_hat = fit_initial_state(model, u_arr, y_arr)
    else:
        if estimate_x0:
            start = estimate_initial_state(model, u_arr, y_arr)
        elif x0 is not None:
            start = np.array(as_vector(x0, "x0", length=model.n_states))
        else:
            start = np.zeros(model.n_states)
        if steps is None:
            y_hat, _ = discrete_response(model, u_arr, start)
        else:
            y_hat = predict_model(model, u_arr, y_arr, steps, start)
    fits = fit_percent(y_arr, y_hat)
    return Comparison(
        fit_percent={name: float(f) for name, f in zip(model.output_names, fits, strict=True)},
        y_hat=y_hat,
        x0=start,
        steps=steps,
    )
