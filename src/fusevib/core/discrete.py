"""The fast kernel that runs a discrete-time state-space model over a record.

The state recursion ``x[k+1] = A x[k] + B u[k]`` runs in the modal coordinates of ``A`` by a
blocked scan in matrix products (:func:`fusevib.core.propagation.propagate`), tens of times
faster than a Python loop over samples and exact to rounding.
"""

from __future__ import annotations

import numpy as np

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.propagation import propagate
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array, as_vector


def _discrete(model: StateSpaceModel) -> None:
    """Refuse a continuous-time model."""
    if model.dt is None:
        raise ValidationError("model: expected a discrete-time model (dt set), got continuous time")


def discrete_response(
    model: StateSpaceModel, u: ArrayInput, x0: ArrayInput | None = None
) -> tuple[FloatArray, FloatArray]:
    """Compute the outputs and states of a discrete-time model, fast (innovations set to zero).

    The library's loops (identification, refinement, prediction) call this directly on arrays;
    users simulate with :func:`fusevib.simulate`, which calls it for a discrete model and
    returns a :class:`~fusevib.analysis.transient.SimulationResult`.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    u : array_like, shape (n_samples, n_inputs)
        Inputs, in the model's input units.
    x0 : array_like, shape (n_states,), optional
        Initial state; zero by default.

    Returns
    -------
    y : ndarray, shape (n_samples, n_outputs)
        Simulated outputs.
    x : ndarray, shape (n_samples, n_states)
        State trajectory.

    Raises
    ------
    ModelError
        If the response overflows: the model is unstable (a pole outside the unit circle) and
        the record is too long for it, or the inputs are too large.
    """
    _discrete(model)
    u_arr = as_signal_array(u, "u", n_channels=model.n_inputs, copy=False)
    start = None if x0 is None else as_vector(x0, "x0", length=model.n_states)
    with np.errstate(over="ignore", invalid="ignore"):
        x = propagate(model.A, u_arr @ model.B.T, start)
        y: FloatArray = x @ model.C.T + u_arr @ model.D.T
    if not np.isfinite(y).all():
        _diverged(model, y)
    return y, x


def _diverged(model: StateSpaceModel, y: FloatArray) -> None:
    """Explain a response that overflowed: name the unstable pole, or the sample."""
    first = int(np.flatnonzero(~np.isfinite(y).all(axis=1))[0])
    radius = float(np.max(np.abs(np.linalg.eigvals(model.A)))) if model.n_states else 0.0
    if radius > 1.0:
        raise ModelError(
            f"model: the model is unstable (its largest pole has |z| = {radius:.6g} > 1), and "
            f"its response overflows at sample {first + 1} of {y.shape[0]}; identify a stable "
            "model (stable=True), or simulate a shorter record"
        )
    raise ModelError(
        f"model: the response overflows at sample {first + 1} of {y.shape[0]} although the "
        f"model is stable (largest |z| = {radius:.6g}); the inputs or x0 are too large"
    )
