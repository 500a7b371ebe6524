"""The fast kernel that runs a discrete-time state-space model over a record.

The state recursion ``x[k+1] = A x[k] + B u[k]`` runs in the modal coordinates of ``A`` by a
blocked scan in matrix products (:func:`fusevib.core.recursion.propagate`), tens of times
faster than a Python loop over samples and exact to rounding.
"""

from __future__ import annotations

from fusevib.core.exceptions import ValidationError
from fusevib.core.recursion import propagate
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
    """
    _discrete(model)
    u_arr = as_signal_array(u, "u", n_channels=model.n_inputs)
    start = None if x0 is None else as_vector(x0, "x0", length=model.n_states)
    x = propagate(model.A, u_arr @ model.B.T, start)
    y: FloatArray = x @ model.C.T + u_arr @ model.D.T
    return y, x
