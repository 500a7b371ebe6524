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

The optimiser (:class:`Solver`) is by default Levenberg-Marquardt with Marquardt's diagonal
scaling on the Gauss-Newton normal equations, whose matrix ``J^T J`` is assembled from the
analytic forward sensitivities (:mod:`fusevib.identification.pem_gradient`) without forming
the Jacobian: one iteration costs one batched filtering of the data and one Gram matrix,
instead of one simulation per parameter.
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


@dataclass(frozen=True)
class _Outcome:
    theta: FloatArray
    evaluations: int
    jacobians: int
    converged: bool


def _finite_difference(problem: Problem, theta: FloatArray, r: FloatArray) -> FloatArray:
    """Forward-difference Jacobian (the fallback when ``A - K C`` is defective)."""
    J = np.empty((r.size, theta.size))
    for t in range(theta.size):
        step = 1e-7 * max(1.0, abs(theta[t]))
        shifted = theta.copy()
        shifted[t] += step
        J[:, t] = (problem.residual(shifted) - r) / step
    return J


def _normal_equations(
    problem: Problem, theta: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Residuals, ``J^T J`` and ``J^T r`` at ``theta`` (analytic, else finite differences)."""
    lin = problem.linearise(theta)
    if lin is not None:
        H, g = lin.normal_equations()
        return lin.residual, H, g
    r = problem.residual(theta)
    J = _finite_difference(problem, theta, r)
    return r, J.T @ J, J.T @ r


def _levenberg_marquardt(
    problem: Problem,
    theta0: FloatArray,
    max_evaluations: int,
    *,
    ftol: float,
    xtol: float = 1e-10,
) -> _Outcome:
    """Minimise ``||r||^2`` by Levenberg-Marquardt (Nielsen's damping update).

    The step solves ``(H + lam diag(H)) d = -g`` (Marquardt's scaling makes it invariant to
    the parameters' units). A step is kept only if it lowers the cost, so the result is never
    worse than the start. Stops when a kept step lowers the cost by less than ``ftol`` of it,
    or moves the scaled parameters by less than ``xtol`` of their norm.
    """
    import scipy.linalg

    theta = theta0.copy()
    with np.errstate(over="ignore", invalid="ignore"):  # checked below
        r, H, g = _normal_equations(problem, theta)
    if not (np.all(np.isfinite(H)) and np.all(np.isfinite(g))):
        raise ModelError(
            "model: the normal equations of the starting model overflow on these data (its "
            "response grows nearly without bound over the record); start from a model that "
            "fits them better"
        )
    cost = float(r @ r)
    evaluations, jacobians = 1, 1
    lam, nu = 1e-3, 2.0
    while evaluations < max_evaluations:
        scale = np.sqrt(np.diag(H))
        scale[scale <= 1e-300] = 1.0
        Hs = H / scale[:, None] / scale[None, :]
        gs = g / scale
        try:
            factor = scipy.linalg.cho_factor(Hs + lam * np.eye(theta.size))
        except np.linalg.LinAlgError:  # not positive definite in floating point: damp more
            lam, nu = lam * nu, 2 * nu
            if lam > 1e16:
                return _Outcome(theta, evaluations, jacobians, False)
            continue
        step_s = -scipy.linalg.cho_solve(factor, gs)
        step = step_s / scale
        predicted = -(2.0 * gs @ step_s + step_s @ Hs @ step_s)  # reduction of ||r||^2
        trial = theta + step
        r_new = problem.residual(trial)
        evaluations += 1
        new_cost = float(r_new @ r_new) if np.all(np.isfinite(r_new)) else np.inf
        if new_cost < cost and predicted > 0:
            rho = float((cost - new_cost) / predicted)
            small_step = np.linalg.norm(step_s) <= xtol * (np.linalg.norm(scale * theta) + xtol)
            small_gain = cost - new_cost <= ftol * cost
            if small_step or small_gain:
                return _Outcome(trial, evaluations, jacobians, True)
            with np.errstate(over="ignore", invalid="ignore"):  # checked below
                linearised = _normal_equations(problem, trial)
            jacobians += 1
            if not (np.all(np.isfinite(linearised[1])) and np.all(np.isfinite(linearised[2]))):
                lam, nu = lam * nu, 2 * nu  # no Jacobian there: refuse the step, damp more
                if lam > 1e16:
                    return _Outcome(theta, evaluations, jacobians, False)
                continue
            theta, cost = trial, new_cost
            r, H, g = linearised
            lam = max(lam * max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3.0), 1e-12)
            nu = 2.0
        else:
            lam, nu = lam * nu, 2 * nu
            if lam > 1e16 or not np.isfinite(lam):
                return _Outcome(theta, evaluations, jacobians, True)
    return _Outcome(theta, evaluations, jacobians, False)


def _scipy(problem: Problem, theta0: FloatArray, max_evaluations: int, analytic: bool) -> _Outcome:
    """``scipy.optimize.least_squares`` (trust-region reflective), analytic or 2-point Jacobian."""
    import scipy.optimize

    def residual(theta: FloatArray) -> FloatArray:
        r = problem.residual(theta)
        return r if np.all(np.isfinite(r)) else np.full(r.size, 1e6)

    def jacobian(theta: FloatArray) -> FloatArray:
        lin = problem.linearise(theta)
        if lin is not None:
            return lin.jacobian()
        return _finite_difference(problem, theta, residual(theta))

    if analytic:
        result = scipy.optimize.least_squares(
            residual, theta0, jac=jacobian, method="trf", x_scale="jac", max_nfev=max_evaluations
        )
    else:
        result = scipy.optimize.least_squares(
            residual, theta0, jac="2-point", method="trf", x_scale="jac", max_nfev=max_evaluations
        )
    r0 = residual(theta0)
    theta = result.x if np.sum(result.fun**2) <= np.sum(r0**2) else theta0
    return _Outcome(theta, int(result.nfev), int(result.njev or 0), bool(result.success))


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
        Levenberg-Marquardt stops when a step lowers the cost by less than this fraction of
        it (MATLAB ``ssest``'s default tolerance, 0.01 %), or moves the scaled parameters by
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
        outcome = _levenberg_marquardt(problem, theta0, max_evaluations, ftol=tolerance)
    else:
        outcome = _scipy(problem, theta0, max_evaluations, solver is Solver.SCIPY_TRF)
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
