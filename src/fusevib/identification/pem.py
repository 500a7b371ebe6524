"""Prediction-error refinement of an identified model (as MATLAB's ``ssest`` after ``n4sid``).

Starting from a (subspace) estimate, minimise over the model's parameters either

- the **simulation** error ``sum_k ||y[k] - yhat[k]||^2`` (output-error fit, the criterion of
  ``compare`` without a horizon), or
- the **one-step prediction** error of the innovation-form predictor
  ``x[k+1] = (A - K C) x[k] + (B - K D) u[k] + K y[k]`` (maximum likelihood for Gaussian
  innovations),

with each output divided by its RMS so that every channel counts equally.

Parameterisation (:mod:`fusevib.identification.pem_parameters`): ``A`` in real modal form,
either stable by construction (``stable=True``: every iterate has its poles strictly inside
the unit circle) or free (``stable=False``: poles may sit on or outside the unit circle, for
integrators and open-loop-unstable plants). ``B``, ``C``, ``D`` (when estimated), ``K``
(prediction criterion) and ``x0`` are free. An unstable ``A`` needs the prediction criterion
(the simulation of an unstable model diverges); there only the predictor ``A - K C`` has to
be stable, and it is kept so: a step that would make it unstable is rejected (with an unstable
predictor the initial state's growing free response would fit the end of the record).

The optimiser (:class:`Solver`) is by default Levenberg-Marquardt
(:func:`~fusevib.identification.pem_solvers.levenberg_marquardt`) on the Gauss-Newton normal
equations, whose matrix ``J^T J`` is assembled from the analytic forward sensitivities
(:mod:`fusevib.identification.pem_gradient`) without forming the Jacobian: one iteration costs
one batched filtering of the data and one Gram matrix, instead of one simulation per parameter.
"""

from __future__ import annotations

import enum
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array, as_vector
from fusevib.identification.experiments import as_records
from fusevib.identification.pem_gradient import Problem
from fusevib.identification.pem_parameters import Layout, modal_form, poles_to_theta
from fusevib.identification.pem_solvers import (
    StartOverflowError,
    levenberg_marquardt,
    scipy_least_squares,
)


class Criterion(enum.Enum):
    """What the refinement minimises."""

    SIMULATION = "simulation"
    PREDICTION = "prediction"


class Solver(enum.Enum):
    """How the refinement minimises.

    ``LEVENBERG_MARQUARDT`` (default): Levenberg-Marquardt on the normal equations built from
    the analytic Jacobian's factored form. ``SCIPY_TRF``: ``scipy.optimize.least_squares``
    (trust-region reflective) with the analytic Jacobian formed explicitly. ``FINITE_DIFFERENCE``:
    the same with a finite-difference Jacobian (one simulation per parameter and iteration; the
    solver of fusevib 0.x, kept for comparison).
    """

    LEVENBERG_MARQUARDT = "lm"
    SCIPY_TRF = "scipy-trf"
    FINITE_DIFFERENCE = "finite-difference"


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
        Function (residual) evaluations used.
    converged : bool
        The optimiser met its tolerance.
    jacobian_evaluations : int
        Jacobians (or normal equations) evaluated.
    solver : Solver
        The optimiser used.
    stable : bool
        The poles were constrained inside the unit circle.
    """

    model: StateSpaceModel
    x0: list[FloatArray]
    cost_before: float
    cost_after: float
    iterations: int
    converged: bool
    jacobian_evaluations: int = 0
    solver: Solver = Solver.LEVENBERG_MARQUARDT
    stable: bool = True


def keep_stable(model: StateSpaceModel, criterion: Criterion, *, requested: bool) -> bool:
    """Return the ``stable`` argument for refining ``model``: ``requested``, or the start's own.

    Under the simulation criterion a start whose poles are all strictly inside the unit circle
    is refined with ``stable=True``: an unstable model's simulation diverges, so its fit to a
    finite record is no evidence for it (on the measured dryer record, given 1,000
    evaluations, free poles from its order-12 subspace models move out to ``|z|`` = 1.001 and
    1.013, following the record's slow drift). A start with a pole on or outside
    the circle (an integrator, an unstable plant), or the prediction criterion (whose
    predictor is stable whatever ``A``), leaves the poles free unless ``requested``. The
    test is strict (``|z| < 1``), with no margin: a pole a rounding above 1 is left free, as
    identified.

    Parameters
    ----------
    model : StateSpaceModel
        The starting model (discrete time).
    criterion : Criterion
        What the refinement minimises.
    requested : bool
        The user asked for a stable model.

    Returns
    -------
    bool
    """
    if not model.is_discrete:
        raise ValidationError("model: expected a discrete-time model, got continuous time")
    if requested:
        return True
    inside = bool(np.all(np.abs(model.poles()) < 1.0))
    return criterion is Criterion.SIMULATION and inside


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
    stable: bool = True,
    solver: Solver = Solver.LEVENBERG_MARQUARDT,
    tolerance: float = 1e-4,
) -> Refinement:
    """Refine ``model`` by minimising the simulation or prediction error on ``(u, y)``.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time starting model (e.g. ``SubspaceID(...).fit(...).model_``) with distinct
        poles.
    u : array_like (n_samples, n_inputs), or a list of them (one per experiment)
        Inputs.
    y : array_like (n_samples, n_outputs), or a list of them
        Measured outputs.
    criterion : Criterion, default SIMULATION
        ``PREDICTION`` also refines ``K``, keeping the predictor ``A - K C`` stable (a step
        that would make it unstable is rejected). It starts from ``model.K`` when that gives a
        stable predictor, else from ``K = 0`` when ``A`` is stable, else from the Kalman gain
        of unit noise covariances.
    x0 : array_like (n_states,), or a list of them (one per experiment), optional
        Starting initial states; zero by default.
    estimate_x0 : bool, default True
        Refine each experiment's initial state too.
    feedthrough : bool, optional
        Refine ``D``; by default when ``model.D`` is not all zero.
    max_evaluations : int, default 200
        Budget of cost evaluations.
    stable : bool, default True
        Keep every pole strictly inside the unit circle. ``False`` leaves the poles free
        (integrators, unstable plants; use the prediction criterion for an unstable plant).
    solver : Solver, default LEVENBERG_MARQUARDT
        The optimiser.
    tolerance : float, default 1e-4
        Levenberg-Marquardt stops when the improvement the next Gauss-Newton step predicts
        is less than this fraction of the cost (MATLAB ``ssest``'s ``Tolerance``, whose
        default is 0.01 % of expected improvement), or a step moves the scaled parameters by
        less than ``1e-10`` of their norm.

    Returns
    -------
    Refinement
        The refined model (modal coordinates), initial states and costs.
    """
    if model.dt is None:
        raise ValidationError("model: expected a discrete-time model, got continuous time")
    criterion, solver = Criterion(criterion), Solver(solver)
    if max_evaluations < 1:
        raise ValidationError(f"max_evaluations: expected at least 1, got {max_evaluations}")
    if not 0.0 <= tolerance < 1.0:
        raise ValidationError(f"tolerance: expected a fraction in [0, 1), got {tolerance}")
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
    T, pairs, reals = modal_form(model)
    Tinv = np.linalg.inv(T)
    n, m, p = model.n_states, model.n_inputs, model.n_outputs
    layout = Layout(n, m, p, pairs, reals, use_d, with_k, estimate_x0, n_exp, bool(stable))
    K0 = _starting_gain(model) if with_k else np.zeros((n, p))
    fixed_x0 = np.concatenate([Tinv @ s0 for s0 in starts])
    theta0 = np.concatenate(
        [
            poles_to_theta(Tinv @ model.A @ T, pairs, reals, layout.stable),
            (Tinv @ model.B).ravel(),
            (model.C @ T).ravel(),
            model.D.ravel() if use_d else np.zeros(0),
            (Tinv @ K0).ravel() if with_k else np.zeros(0),
            fixed_x0 if estimate_x0 else np.zeros(0),
        ]
    )
    y_scale = np.sqrt(np.mean(np.vstack(ys) ** 2, axis=0))
    y_scale[y_scale == 0.0] = 1.0
    problem = Problem(layout, us, ys, y_scale, model.D, fixed_x0)
    r0 = problem.residual(theta0)
    if not np.all(np.isfinite(r0)):
        raise ModelError(
            "model: the starting predictor A - K C is unstable and no stabilising K was found"
            if with_k
            else "model: the simulation of the starting model overflows (unstable A); "
            "use criterion='prediction'"
        )
    if solver is Solver.LEVENBERG_MARQUARDT:
        try:
            outcome = levenberg_marquardt(problem, theta0, max_evaluations, ftol=tolerance)
        except StartOverflowError as exc:
            raise ModelError(
                "model: the normal equations of the starting model overflow on these data (its "
                "response grows nearly without bound over the record); start from a model that "
                "fits them better"
            ) from exc
    else:
        outcome = scipy_least_squares(
            problem, theta0, max_evaluations, analytic=solver is Solver.SCIPY_TRF
        )
    A, B, C, D, K, xs = problem.matrices(outcome.theta)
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
    r = problem.residual(outcome.theta)
    return Refinement(
        model=refined,
        x0=[np.asarray(xs[e * n : (e + 1) * n], dtype=float) for e in range(n_exp)],
        cost_before=float(np.sum(r0**2) / r0.size),
        cost_after=float(np.sum(r**2) / r.size),
        iterations=outcome.evaluations,
        converged=outcome.converged,
        jacobian_evaluations=outcome.jacobians,
        solver=solver,
        stable=layout.stable,
    )


def _starting_gain(model: StateSpaceModel) -> FloatArray:
    """Return a gain with a stable predictor ``A - K C``: ``model.K``, zero or a Kalman gain.

    ``model.K`` when its predictor is stable; else zero when ``A`` is stable; else the Kalman
    gain of unit noise covariances (stabilising when ``(A, C)`` is detectable).
    """
    n, p = model.n_states, model.n_outputs

    def stable(K: FloatArray) -> bool:
        return n == 0 or bool(np.max(np.abs(np.linalg.eigvals(model.A - K @ model.C))) < 1.0)

    if model.K is not None and stable(model.K):
        return model.K
    if stable(np.zeros((n, p))):
        return np.zeros((n, p))
    import scipy.linalg

    try:
        P = scipy.linalg.solve_discrete_are(model.A.T, model.C.T, np.eye(n), np.eye(p))
    except (np.linalg.LinAlgError, ValueError) as error:
        raise ModelError(
            f"model: A is unstable and (A, C) has no stabilising Kalman gain ({error})"
        ) from error
    gain: FloatArray = model.A @ P @ model.C.T @ np.linalg.inv(model.C @ P @ model.C.T + np.eye(p))
    return gain
