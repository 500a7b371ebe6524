"""Prediction-error refinement of an identified model (as MATLAB's ``ssest`` after ``n4sid``).

Starting from a (subspace) estimate, minimise over the model's parameters either

- the **simulation** error ``sum_k ||y[k] - yhat[k]||^2`` (output-error fit, the criterion of
  ``compare`` without a horizon), or
- the **one-step prediction** error of the innovation-form predictor
  ``x[k+1] = (A - K C) x[k] + (B - K D) u[k] + K y[k]`` (maximum likelihood for Gaussian
  innovations),

with each output divided by its RMS so that every channel counts equally.

Parameterisation (stable by construction): ``A`` is put in real modal form, one 2x2 block
``r [[cos phi, sin phi], [-sin phi, cos phi]]`` per complex pole pair ``r exp(+-i phi)`` and a
1x1 block ``z`` per real pole; ``r = exp(-exp(s))`` and ``z = tanh(t)`` with ``s``, ``t`` free,
so every iterate has all its poles strictly inside the unit circle. ``B``, ``C``, ``D`` (when
estimated), ``K`` (prediction criterion) and ``x0`` are free. The predictor ``A - K C`` is not
constrained; if it ends unstable a :class:`PredictorStabilityWarning` is raised.

The optimiser is ``scipy.optimize.least_squares`` (trust-region reflective, finite-difference
Jacobian): the cost of one iteration grows with the number of parameters times the record
length, so refinement suits models up to a few hundred parameters.
"""

from __future__ import annotations

import enum
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.recursion import propagate
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array, as_vector
from fusevib.identification.experiments import as_records


class Criterion(enum.Enum):
    """What the refinement minimises."""

    SIMULATION = "simulation"
    PREDICTION = "prediction"


class PredictorStabilityWarning(UserWarning):
    """The refined one-step predictor ``A - K C`` has poles outside the unit circle."""


@dataclass(frozen=True)
class Refinement:
    """Result of :func:`refine`.

    Attributes
    ----------
    model : StateSpaceModel
        Refined model (modal state coordinates).
    x0 : list of ndarray, shape (n_states,) each
        Refined initial state of each experiment, in the refined model's coordinates.
    cost_before, cost_after : float
        Mean squared scaled error before and after.
    iterations : int
        Function evaluations used.
    converged : bool
        The optimiser met its tolerance.
    """

    model: StateSpaceModel
    x0: list[FloatArray]
    cost_before: float
    cost_after: float
    iterations: int
    converged: bool


@dataclass(frozen=True)
class _Layout:
    """Where each parameter lives in the vector ``theta``."""

    n: int
    m: int
    p: int
    pairs: int  # complex pairs come first in the modal form, then real poles
    reals: int
    feedthrough: bool
    with_k: bool
    with_x0: bool
    n_experiments: int = 1

    @property
    def sizes(self) -> list[tuple[str, int]]:
        n, m, p = self.n, self.m, self.p
        return [
            ("poles", 2 * self.pairs + self.reals),
            ("B", n * m),
            ("C", p * n),
            ("D", p * m if self.feedthrough else 0),
            ("K", n * p if self.with_k else 0),
            ("x0", n * self.n_experiments if self.with_x0 else 0),
        ]

    def unpack(self, theta: FloatArray) -> dict[str, FloatArray]:
        parts, start = {}, 0
        for key, size in self.sizes:
            parts[key] = theta[start : start + size]
            start += size
        return parts


def _modal_form(model: StateSpaceModel) -> tuple[FloatArray, int, int]:
    """Real modal transformation ``T`` (pairs first), and the counts of pairs and real poles."""
    eigenvalues, V = np.linalg.eig(model.A)
    if np.linalg.cond(V) > 1e8:
        raise ModelError("model: A has (nearly) repeated poles; refine needs distinct poles")
    columns, real_columns = [], []
    pairs = 0
    for lam, v in zip(eigenvalues, V.T, strict=True):
        if abs(lam.imag) <= 1e-12 * max(1.0, abs(lam)):
            real_columns.append(v.real / np.linalg.norm(v.real))
        elif lam.imag > 0:
            columns += [v.real, v.imag]
            pairs += 1
    T = np.column_stack(columns + real_columns)
    return T, pairs, len(real_columns)


def _poles_to_theta(A_modal: FloatArray, pairs: int, reals: int) -> FloatArray:
    values = []
    for k in range(pairs):
        a, b = A_modal[2 * k, 2 * k], A_modal[2 * k, 2 * k + 1]
        r = min(np.hypot(a, b), 1.0 - 1e-12)
        values += [np.log(-np.log(r)), np.arctan2(b, a)]
    for k in range(reals):
        z = float(np.clip(A_modal[2 * pairs + k, 2 * pairs + k], -1 + 1e-12, 1 - 1e-12))
        values.append(np.arctanh(z))
    return np.asarray(values)


def _theta_to_A(theta: FloatArray, pairs: int, reals: int) -> FloatArray:
    n = 2 * pairs + reals
    A = np.zeros((n, n))
    for k in range(pairs):
        r = np.exp(-np.exp(theta[2 * k]))
        phi = theta[2 * k + 1]
        A[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = r * np.array(
            [[np.cos(phi), np.sin(phi)], [-np.sin(phi), np.cos(phi)]]
        )
    for k in range(reals):
        A[2 * pairs + k, 2 * pairs + k] = np.tanh(theta[2 * pairs + k])
    return A


def refine(
    model: StateSpaceModel,
    u: ArrayInput | Sequence[ArrayInput],
    y: ArrayInput | Sequence[ArrayInput],
    *,
    criterion: Criterion = Criterion.SIMULATION,
    x0: ArrayInput | Sequence[ArrayInput] | None = None,
    estimate_x0: bool = True,
    feedthrough: bool | None = None,
    max_evaluations: int = 200,
) -> Refinement:
    """Refine ``model`` by minimising the simulation or prediction error on ``(u, y)``.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time starting model (e.g. ``SubspaceID(...).fit(...).model_``).
    u : array_like (n_samples, n_inputs), or a list of them (one per experiment)
        Inputs.
    y : array_like (n_samples, n_outputs), or a list of them
        Measured outputs.
    criterion : Criterion, default SIMULATION
        ``PREDICTION`` also refines ``K`` (a model without ``K`` starts from ``K = 0``).
    x0 : array_like (n_states,), or a list of them (one per experiment), optional
        Starting initial states; zero by default.
    estimate_x0 : bool, default True
        Refine each experiment's initial state too.
    feedthrough : bool, optional
        Refine ``D``; by default when ``model.D`` is not all zero.
    max_evaluations : int, default 200
        Budget of cost evaluations.
    """
    import scipy.optimize

    if model.dt is None:
        raise ValidationError("model: expected a discrete-time model, got continuous time")
    criterion = Criterion(criterion)
    us = [as_signal_array(ui, "u", n_channels=model.n_inputs) for ui in as_records(u, "u")]
    ys = [as_signal_array(yi, "y", n_channels=model.n_outputs) for yi in as_records(y, "y")]
    if len(us) != len(ys) or any(a.shape[0] != b.shape[0] for a, b in zip(us, ys, strict=False)):
        raise ValidationError("y: expected the same experiments and sample counts as u")
    n_exp = len(us)
    if x0 is None:
        starts = [np.zeros(model.n_states)] * n_exp
    else:
        given = list(x0) if n_exp > 1 else [x0]  # type: ignore[arg-type]
        if len(given) != n_exp:
            raise ValidationError(f"x0: expected {n_exp} initial states, got {len(given)}")
        starts = [np.array(as_vector(v, "x0", length=model.n_states)) for v in given]
    use_d = bool(np.any(model.D)) if feedthrough is None else bool(feedthrough)
    with_k = criterion is Criterion.PREDICTION
    T, pairs, reals = _modal_form(model)
    Tinv = np.linalg.inv(T)
    n, m, p = model.n_states, model.n_inputs, model.n_outputs
    layout = _Layout(n, m, p, pairs, reals, use_d, with_k, estimate_x0, n_exp)
    K0 = np.zeros((n, p)) if model.K is None else model.K
    pieces = [
        _poles_to_theta(Tinv @ model.A @ T, pairs, reals),
        (Tinv @ model.B).ravel(),
        (model.C @ T).ravel(),
        model.D.ravel() if use_d else np.zeros(0),
        (Tinv @ K0).ravel() if with_k else np.zeros(0),
        np.concatenate([Tinv @ s0 for s0 in starts]) if estimate_x0 else np.zeros(0),
    ]
    theta0 = np.concatenate(pieces)
    y_scale = np.sqrt(np.mean(np.vstack(ys) ** 2, axis=0))
    y_scale[y_scale == 0.0] = 1.0
    fixed_x0 = np.concatenate([Tinv @ s0 for s0 in starts])
    fixed_d = model.D

    def matrices(theta: FloatArray) -> tuple[FloatArray, ...]:
        part = layout.unpack(theta)
        A = _theta_to_A(part["poles"], pairs, reals)
        B = part["B"].reshape(n, m)
        C = part["C"].reshape(p, n)
        D = part["D"].reshape(p, m) if use_d else fixed_d
        K = part["K"].reshape(n, p) if with_k else np.zeros((n, p))
        xs = part["x0"] if estimate_x0 else fixed_x0
        return A, B, C, D, K, xs

    def residual(theta: FloatArray) -> FloatArray:
        A, B, C, D, K, xs = matrices(theta)
        errors = []
        with np.errstate(all="ignore"):  # an unstable predictor overflows; caught below
            for e, (ue, ye) in enumerate(zip(us, ys, strict=True)):
                start = xs[e * n : (e + 1) * n]
                if with_k:
                    states = propagate(A - K @ C, ue @ (B - K @ D).T + ye @ K.T, start)
                else:
                    states = propagate(A, ue @ B.T, start)
                errors.append(((ye - states @ C.T - ue @ D.T) / y_scale).ravel())
        flat: FloatArray = np.concatenate(errors)
        if not np.all(np.isfinite(flat)):
            return np.full(flat.size, 1e6)
        return flat

    r0 = residual(theta0)
    result = scipy.optimize.least_squares(
        residual, theta0, method="trf", x_scale="jac", max_nfev=max_evaluations
    )
    theta = result.x if np.sum(result.fun**2) <= np.sum(r0**2) else theta0
    A, B, C, D, K, xs = matrices(theta)
    refined = model.replace(
        A=A,
        B=B,
        C=C,
        D=D,
        K=K if with_k else (None if model.K is None else Tinv @ model.K),
        state_names=(),
    )
    if with_k and np.max(np.abs(np.linalg.eigvals(A - K @ C))) >= 1.0:
        warnings.warn(
            "the refined one-step predictor A - K C is unstable; prefer criterion='simulation'",
            PredictorStabilityWarning,
            stacklevel=2,
        )
    size = r0.size
    return Refinement(
        model=refined,
        x0=[np.asarray(xs[e * n : (e + 1) * n], dtype=float) for e in range(n_exp)],
        cost_before=float(np.sum(r0**2) / size),
        cost_after=float(np.sum(residual(theta) ** 2) / size),
        iterations=int(result.nfev),
        converged=bool(result.success),
    )
