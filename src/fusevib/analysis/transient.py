"""Exact discretisation and time simulation of linear state-space models.

For a continuous model ``x' = A x + B u`` sampled every ``dt`` the transition over one step
is exact for the chosen inter-sample behaviour of the input:

* zero-order hold (``Hold.ZOH``, input constant over each step)::

    x[k+1] = Phi x[k] + Gamma0 u[k],   Phi = e^{A dt},   Gamma0 = int_0^dt e^{A s} ds B

* first-order hold (``Hold.FOH``, input linear between samples, the "triangle hold")::

    x[k+1] = Phi x[k] + (Gamma0 - Gamma1) u[k] + Gamma1 u[k+1],
    Gamma1 = 1/dt int_0^dt e^{A (dt - s)} s ds B

``Phi``, ``Gamma0`` and ``Gamma1`` are blocks of one matrix exponential
``expm([[A, B, 0], [0, 0, I], [0, 0, 0]] dt)`` (Van Loan's method), so no quadrature is
involved. A step load is reproduced exactly by ZOH; a smooth load (sine) with error
``O(dt^2)`` by FOH.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.analysis.modal_recursion import RECORDS_PER_PASS, ModalRecursion, block_structure
from fusevib.core.discrete import discrete_response
from fusevib.core.exceptions import ValidationError
from fusevib.core.propagation import (
    OutputPropagator,
    equal_length_batches,
    propagate,
    propagate_outputs,
)
from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import (
    ArrayInput,
    FloatArray,
    as_enum,
    as_scalar,
    as_signal_array,
    as_vector,
)


class Hold(enum.Enum):
    """How the input behaves between samples."""

    ZOH = "zoh"
    FOH = "foh"


@dataclass(frozen=True, eq=False)
class HoldMatrices:
    """``Phi``, ``Gamma0``, ``Gamma1`` of one exact step of ``dt`` s (``Gamma1`` is zero for ZOH)."""

    Phi: FloatArray
    Gamma0: FloatArray
    Gamma1: FloatArray
    dt: float


def as_hold(value: Hold | str) -> Hold:
    """``value`` as a :class:`Hold` (``Hold.FOH`` or ``"foh"``); an error naming ``hold``."""
    return as_enum(value, Hold, "hold")


def hold_matrices(A: FloatArray, B: FloatArray, dt: float, hold: Hold | str) -> HoldMatrices:
    """Compute the exact one-step matrices of ``x' = A x + B u`` (Van Loan's method).

    Parameters
    ----------
    A : ndarray, shape (n_states, n_states)
        Continuous state matrix (1/s).
    B : ndarray, shape (n_states, n_inputs)
        Input matrix.
    dt : float
        Step (s).
    hold : Hold or str
        The input between samples: ``ZOH`` (constant) or ``FOH`` (linear).

    Returns
    -------
    HoldMatrices
        ``Phi``, ``Gamma0`` and ``Gamma1`` (zero for ZOH).
    """
    hold = as_hold(hold)
    n, m = B.shape
    step = as_scalar(dt, "dt", positive=True, unit="s")
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = A
    big[:n, n : n + m] = B
    big[n : n + m, n + m :] = np.eye(m)
    E = scipy.linalg.expm(big * step)
    Phi = E[:n, :n]
    Gamma0 = E[:n, n : n + m]
    Gamma1 = E[:n, n + m :] / step if hold is Hold.FOH else np.zeros((n, m))
    return HoldMatrices(Phi=Phi, Gamma0=Gamma0, Gamma1=Gamma1, dt=step)


def discretize(model: StateSpaceModel, dt: float, hold: Hold | str = Hold.ZOH) -> StateSpaceModel:
    """Exact discrete-time equivalent of a continuous model, sample time ``dt`` (s).

    For FOH the result is in standard form with the shifted state ``xi = x - Gamma1 u``::

        xi[k+1] = Phi xi[k] + (Gamma0 + (Phi - I) Gamma1) u[k],   y = C xi + (D + C Gamma1) u

    (the same as ``scipy.signal.cont2discrete(..., method="foh")``). The innovation gain, if
    any, is dropped: it belongs to a noise model identified in discrete time.

    Parameters
    ----------
    model : StateSpaceModel
        Continuous-time model.
    dt : float
        Sample time (s).
    hold : Hold or str, default ZOH
        The input between samples.

    Returns
    -------
    StateSpaceModel
        Discrete-time model with ``dt`` set.
    """
    if model.is_discrete:
        raise ValidationError(f"model: expected a continuous-time model, got dt = {model.dt} s")
    hm = hold_matrices(model.A, model.B, dt, hold)
    B = hm.Gamma0 + (hm.Phi - np.eye(model.n_states)) @ hm.Gamma1
    D = model.D + model.C @ hm.Gamma1
    return model.replace(A=hm.Phi, B=B, D=D, K=None, dt=hm.dt)


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Outputs and states of a simulation (as python-control's ``TimeResponseData``).

    Attributes
    ----------
    outputs : TimeSignals
        ``y``, shape (n_samples, n_outputs), named after the model's outputs, with its units.
    states : ndarray, shape (n_samples, n_states), or None
        The (physical) state ``x`` at every sample; None when not asked for
        (``simulate(..., states=False)``).
    """

    outputs: TimeSignals
    states: FloatArray | None

    @property
    def time(self) -> FloatArray:
        """Sample times (s), shape (n_samples,)."""
        return self.outputs.time


def _transition(
    model: StateSpaceModel, dt: float | None, hold: Hold | str
) -> tuple[float, FloatArray, FloatArray]:
    """``dt``, ``Phi`` and ``G`` of ``x[k+1] = Phi x[k] + G [u[k]; u[k+1]]``.

    The second block of ``G`` is zero for a discrete model and for ZOH.
    """
    hold = as_hold(hold)  # checked for a discrete model too, where it plays no part
    if model.is_discrete:
        assert model.dt is not None
        if dt is not None and not np.isclose(dt, model.dt, rtol=1e-9):
            raise ValidationError(f"dt: {dt} s differs from the discrete model's dt = {model.dt} s")
        return model.dt, model.A, np.hstack([model.B, np.zeros_like(model.B)])
    if dt is None:
        raise ValidationError("dt: expected the sample time (s) to simulate a continuous model")
    hm = hold_matrices(model.A, model.B, dt, hold)
    return hm.dt, hm.Phi, np.hstack([hm.Gamma0 - hm.Gamma1, hm.Gamma1])


def _pairs(u: FloatArray) -> FloatArray:
    """Rows ``[u[k], u[k+1]]``; the last row only feeds a state after the record, never read."""
    pairs: FloatArray = np.hstack([u, np.vstack([u[1:], u[-1:]])])
    return pairs


def simulate_many(
    model: StateSpaceModel,
    records: Sequence[ArrayInput],
    *,
    dt: float | None = None,
    hold: Hold | str = Hold.ZOH,
    x0s: Sequence[ArrayInput] | None = None,
) -> list[FloatArray]:
    """Simulate the outputs of ``model`` for several input records (a load campaign).

    The same as ``simulate(model, u, dt=dt, hold=hold, x0=x0, states=False).outputs.values``
    for each record (to rounding), with the discretisation done once. A model in modal form
    (``A`` couples states in pairs at most, as every structural modal model) runs on
    :class:`fusevib.analysis.modal_recursion.ModalRecursion`: records of equal length are
    stacked and run together, the forcing and the outputs of each time block one matrix
    product each, and the recursion vectorised across the records. Any other model goes
    through the modal scan of :class:`fusevib.core.propagation.OutputPropagator`.

    Parameters
    ----------
    model : StateSpaceModel
        Continuous (discretised exactly with ``hold``) or discrete.
    records : sequence of array_like, each shape (n_samples_k, n_inputs)
        Input records, time first, sampled every ``dt``.
    dt : float, optional
        Sample time (s); required for a continuous model.
    hold : Hold
        Inter-sample input behaviour for a continuous model.
    x0s : sequence of array_like, each shape (n_states,), optional
        Initial state of each record; rest by default.

    Returns
    -------
    list of ndarray, shape (n_samples_k, n_outputs) each
    """
    inputs = [
        as_signal_array(u, f"records[{k}]", n_channels=model.n_inputs)
        for k, u in enumerate(records)
    ]
    for k, u in enumerate(inputs):
        if u.shape[0] < 1:
            raise ValidationError(f"records[{k}]: expected at least one sample, got none")
    if x0s is not None and len(x0s) != len(inputs):
        raise ValidationError(
            f"x0s: expected one initial state per record ({len(inputs)}), got {len(x0s)}"
        )
    starts = [
        np.zeros(model.n_states)
        if x0s is None
        else as_vector(x0s[k], f"x0s[{k}]", length=model.n_states)
        for k in range(len(inputs))
    ]
    step, Phi, G = _transition(model, dt, hold)
    if model.n_states and block_structure(model.A) is not None:
        kernel = (
            ModalRecursion.from_discrete(model)
            if model.is_discrete
            else ModalRecursion.from_continuous(model, step, as_hold(hold) is Hold.FOH)
        )
        return _run_stacked(kernel, inputs, starts)
    propagator = OutputPropagator.prepare(Phi, G, model.C)
    outputs = propagator.many([_pairs(u) for u in inputs], starts)
    return [y + u @ model.D.T for y, u in zip(outputs, inputs, strict=True)]


def _run_stacked(
    kernel: ModalRecursion, inputs: list[FloatArray], starts: list[FloatArray]
) -> list[FloatArray]:
    """Run records of equal length together, a pass of records at a time (bounded copies)."""
    out: list[FloatArray] = [np.empty(0)] * len(inputs)
    for batch in equal_length_batches(inputs, RECORDS_PER_PASS):
        stacked = kernel.run(
            np.stack([inputs[k] for k in batch]), np.stack([starts[k] for k in batch])
        )
        for j, k in enumerate(batch):
            out[k] = stacked[j]
    return out


def simulate(
    model: StateSpaceModel,
    inputs: ArrayInput | TimeSignals,
    *,
    dt: float | None = None,
    hold: Hold | str = Hold.ZOH,
    x0: ArrayInput | None = None,
    states: bool = True,
) -> SimulationResult:
    """Simulate ``model`` for the sampled ``inputs``: the one simulation entry point.

    Continuous models are discretised exactly for the chosen ``hold``; discrete models (an
    identified model, a predictor's) run as they are. Both return one result type.

    Parameters
    ----------
    model : StateSpaceModel
        Continuous (discretised exactly with ``hold``) or discrete (used as is).
    inputs : array_like, shape (n_samples, n_inputs), or TimeSignals
        Input samples, time first, at ``t = k dt``. With :class:`TimeSignals` the time vector
        must be uniform and gives ``dt``.
    dt : float, optional
        Sample time (s). Required for a continuous model given a plain array; for a discrete
        model it must equal ``model.dt`` when given.
    hold : Hold or str, default ZOH
        Inter-sample input behaviour for a continuous model (a discrete model has none).
    x0 : array_like, shape (n_states,), optional
        Initial state (rest by default).
    states : bool, default True
        Also return the state history. Without it the outputs are read straight from the
        modal coordinates (:func:`fusevib.core.propagation.propagate_outputs`), several times
        faster for a model with many states and few outputs.

    Returns
    -------
    SimulationResult
        Time starts at 0 (or at the first time of ``inputs`` when it is a TimeSignals).
    """
    t0 = 0.0
    if isinstance(inputs, TimeSignals):
        t0 = float(inputs.time[0])
        signal_dt = inputs.dt
        if dt is not None and not np.isclose(dt, signal_dt, rtol=1e-9):
            raise ValidationError(f"dt: {dt} s differs from the inputs' sample time {signal_dt} s")
        dt = signal_dt
        u = as_signal_array(inputs.values, "inputs", n_channels=model.n_inputs)
    else:
        u = as_signal_array(inputs, "inputs", n_channels=model.n_inputs)
    if u.shape[0] < 1:
        raise ValidationError("inputs: expected at least one sample, got none")
    x_init = np.zeros(model.n_states) if x0 is None else as_vector(x0, "x0", length=model.n_states)
    step, Phi, G = _transition(model, dt, hold)
    x: FloatArray | None = None
    if model.is_discrete and states:  # the kernel the identification loops use
        y, x = discrete_response(model, u, x0)
    elif states:
        x = propagate(Phi, _pairs(u) @ G.T, x_init)
        y = x @ model.C.T + u @ model.D.T
    else:
        y = propagate_outputs(Phi, _pairs(u), G, model.C, x_init) + u @ model.D.T
    time = t0 + step * np.arange(u.shape[0], dtype=float)
    outputs = TimeSignals(time=time, values=y, names=model.output_names, units=model.output_units)
    return SimulationResult(outputs=outputs, states=x)
