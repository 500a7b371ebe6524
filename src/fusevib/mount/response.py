"""The payload's response on one axis: rigid, passive, feedforward, feedforward + feedback.

The sampled axis of :mod:`fusevib.mount.dynamics` is run from rest on the fuselage's
acceleration, with the command of the configuration (the feedback gain from
:func:`fusevib.mount.feedback.feedback_gain` unless given).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.propagation import propagate
from fusevib.core.validation import FloatArray, as_scalar, as_vector, readonly
from fusevib.mount.dynamics import Axis, Configuration, closed_loop, discretize_mount
from fusevib.mount.feedback import feedback_gain
from fusevib.mount.payload import Mount


@dataclass(frozen=True, eq=False)
class AxisResponse:
    """One axis's payload response, sampled like the fuselage.

    Attributes
    ----------
    acceleration : ndarray, shape (n_samples,)
        The payload's acceleration (m/s^2 or rad/s^2).
    deflection : ndarray, shape (n_samples,)
        The isolator's deflection, payload minus base (m or rad); zeros when rigid.
    command : ndarray, shape (n_samples,)
        The actuator's command ``u`` (m/s^2 or rad/s^2).
    gain : float
        The feedback gain (0 without feedback).
    """

    acceleration: FloatArray
    deflection: FloatArray
    command: FloatArray
    gain: float


def respond(
    mount: Mount,
    axis: Axis,
    fuselage_acceleration: FloatArray,
    dt: float,
    configuration: Configuration,
    predicted_acceleration: FloatArray | None = None,
    *,
    gain: float | None = None,
) -> AxisResponse:
    """Payload response of one axis to the fuselage's acceleration, from rest.

    Parameters
    ----------
    mount : Mount
        The payload, its isolator and its actuator.
    axis : Axis
        Heave, roll or pitch.
    fuselage_acceleration : array_like, shape (n_samples,)
        ``a_f`` (m/s^2 or rad/s^2) at the samples, held over each.
    dt : float
        Sample time (s).
    configuration : Configuration
        Rigid, passive, feedforward, or feedforward + feedback.
    predicted_acceleration : array_like, shape (n_samples,), optional
        ``a_hat``, the predictor's output (row ``k``: the fuselage at ``k + lead``); needed
        for feedforward.
    gain : float, optional
        Feedback gain; default :func:`feedback_gain` of the axis.

    Returns
    -------
    AxisResponse
    """
    a_f = as_vector(fuselage_acceleration, "fuselage_acceleration")
    if configuration is Configuration.RIGID:
        zeros = readonly(np.zeros_like(a_f))
        return AxisResponse(readonly(a_f.copy()), zeros, zeros, 0.0)
    system = discretize_mount(mount, axis, dt)
    command = np.zeros_like(a_f)
    if configuration in (Configuration.FEEDFORWARD, Configuration.FEEDBACK):
        if predicted_acceleration is None:
            raise ValidationError(
                f"predicted_acceleration: needed for {configuration.value}, got None"
            )
        a_hat = as_vector(predicted_acceleration, "predicted_acceleration")
        if a_hat.shape != a_f.shape:
            raise ValidationError(
                f"predicted_acceleration: expected {a_f.shape[0]} samples like "
                f"fuselage_acceleration, got {a_hat.shape[0]}"
            )
        command = -a_hat
    g = 0.0
    if configuration is Configuration.FEEDBACK:
        g = feedback_gain(system) if gain is None else as_scalar(gain, "gain", nonnegative=True)
    A, B, C, D = closed_loop(system, g)
    inputs = np.column_stack([a_f, command])
    states = propagate(np.asarray(A), inputs @ B.T)
    outputs = states @ C.T + inputs @ D.T
    return AxisResponse(
        readonly(outputs[:, 0].copy()),
        readonly(outputs[:, 1].copy()),
        readonly(outputs[:, 2].copy()),
        g,
    )
