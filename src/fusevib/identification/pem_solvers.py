"""The least-squares solvers of prediction-error refinement.

:func:`levenberg_marquardt` minimises ``||r(theta)||^2`` from the Gauss-Newton normal
equations ``(J^T J, J^T r)``, which :class:`~fusevib.identification.pem_gradient.Problem`
assembles without forming ``J``; :func:`scipy_least_squares` hands the problem to
``scipy.optimize.least_squares`` with an explicit Jacobian, for comparison. A solver here is
written by hand because scipy's solvers take the Jacobian itself, whose (N p, P) array the
normal equations avoid (at 20,000 samples x 6 outputs x 1,000 parameters, 1 GB).

Both take any object with ``residual(theta)`` and ``linearise(theta)``
(:class:`LeastSquaresProblem`); ``linearise`` may return ``None``, and the Jacobian is then
taken by forward differences.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from fusevib.core.exceptions import ModelError
from fusevib.core.validation import FloatArray


class Linearised(Protocol):
    """Residuals and Jacobian at a point, as :class:`~fusevib.identification.pem_gradient.Linearisation`."""

    @property
    def residual(self) -> FloatArray:
        """Residuals ``r``, shape (M,)."""
        ...

    def jacobian(self) -> FloatArray:
        """Explicit Jacobian ``d r / d theta``, shape (M, P)."""
        ...

    def normal_equations(self) -> tuple[FloatArray, FloatArray]:
        """``(J^T J, J^T r)``, shapes (P, P) and (P,)."""
        ...


class LeastSquaresProblem(Protocol):
    """What the solvers minimise: ``||residual(theta)||^2``."""

    def residual(self, theta: FloatArray) -> FloatArray:
        """Residuals at ``theta`` (shape (P,)), shape (M,); non-finite where they overflow."""
        ...

    def linearise(self, theta: FloatArray) -> Linearised | None:
        """Residuals and Jacobian at ``theta``, or ``None`` for forward differences."""
        ...


class StartOverflowError(ModelError):
    """The residuals' normal equations overflow at the starting parameters."""


@dataclass(frozen=True)
class Outcome:
    """Where a solver stopped.

    Attributes
    ----------
    theta : ndarray, shape (P,)
        The parameters it ended at (never costlier than the start).
    evaluations, jacobians : int
        Residual and Jacobian (normal-equation) evaluations spent.
    converged : bool
        It stopped on a convergence test rather than on the evaluation budget.
    """

    theta: FloatArray
    evaluations: int
    jacobians: int
    converged: bool


def finite_difference(problem: LeastSquaresProblem, theta: FloatArray, r: FloatArray) -> FloatArray:
    """Forward-difference Jacobian (the fallback when ``A - K C`` is defective).

    Parameters
    ----------
    problem : LeastSquaresProblem
        The residuals.
    theta : ndarray, shape (P,)
        Where to differentiate.
    r : ndarray, shape (M,)
        ``problem.residual(theta)``.

    Returns
    -------
    ndarray, shape (M, P)
        ``d r / d theta``, each column from a step of ``1e-7 max(1, |theta_t|)``.
    """
    J = np.empty((r.size, theta.size))
    for t in range(theta.size):
        step = 1e-7 * max(1.0, abs(theta[t]))
        shifted = theta.copy()
        shifted[t] += step
        J[:, t] = (problem.residual(shifted) - r) / step
    return J


def normal_equations(
    problem: LeastSquaresProblem, theta: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Residuals, ``J^T J`` and ``J^T r`` at ``theta`` (analytic, else finite differences).

    Parameters
    ----------
    problem : LeastSquaresProblem
        The residuals and, when it has one, their analytic linearisation.
    theta : ndarray, shape (P,)
        Where to linearise.

    Returns
    -------
    r : ndarray, shape (M,)
    H : ndarray, shape (P, P)
        ``J^T J``.
    g : ndarray, shape (P,)
        ``J^T r``.
    """
    lin = problem.linearise(theta)
    if lin is not None:
        H, g = lin.normal_equations()
        return lin.residual, H, g
    r = problem.residual(theta)
    J = finite_difference(problem, theta, r)
    return r, J.T @ J, J.T @ r


def gauss_newton_gain(H: FloatArray, g: FloatArray) -> float:
    """Reduction of ``||r||^2`` that the undamped Gauss-Newton step predicts: ``g^T H^+ g``.

    It is ``||P r||^2``, the part of the residual in the range of the Jacobian (``H = J^T J``,
    ``g = J^T r``); small against ``||r||^2`` means the residual is orthogonal to every
    direction the parameters can move it, the first-order condition of a minimum (the
    orthogonality behind Bates & Watts' relative-offset criterion, Technometrics 23, 1981,
    179-183). Unlike the gain of a damped step, it does not vanish far from
    a minimum because the damping is large. A pseudo-inverse at a relative cut-off of 1e-12
    of the scaled ``H`` treats directions the data do not determine as giving nothing.

    Parameters
    ----------
    H : ndarray, shape (P, P)
        ``J^T J``.
    g : ndarray, shape (P,)
        ``J^T r``.

    Returns
    -------
    float
        The predicted reduction of ``||r||^2`` (the residuals' units squared).
    """
    scale = np.sqrt(np.diag(H))
    scale[scale <= 1e-300] = 1.0
    Hs = H / scale[:, None] / scale[None, :]
    gs = g / scale
    w, V = np.linalg.eigh(Hs)
    keep = w > 1e-12 * max(float(w[-1]), 1e-300)
    proj = V[:, keep].T @ gs
    return float(proj @ (proj / w[keep]))


def levenberg_marquardt(
    problem: LeastSquaresProblem,
    theta0: FloatArray,
    max_evaluations: int,
    *,
    ftol: float,
    xtol: float = 1e-10,
) -> Outcome:
    """Minimise ``||r||^2`` by Levenberg-Marquardt (Nielsen's damping update).

    The step solves ``(H + lam S^2) d = -g``. ``S`` is Marquardt's scaling, which makes the
    step invariant to the parameters' units, held at the largest ``sqrt(diag(H))`` met so far
    (Moré, "The Levenberg-Marquardt algorithm: implementation and theory", Lecture Notes in
    Mathematics 630, 1978; MINPACK's ``lmder``): a scaling that shrinks with the curvature
    lets the damping crawl along a curved valley (without it, Brown & Dennis' function is not
    minimised in 2,000 evaluations; ``tests/identification/test_pem_solvers.py``). A step is
    kept only if it lowers the cost, so the result is never worse than the start.

    Stops, converged, when the undamped Gauss-Newton step predicts lowering the cost by at
    most ``ftol`` of it (:func:`gauss_newton_gain`), or a kept step moves the scaled
    parameters by less than ``xtol`` of their norm; the gain of the kept, damped, step is no
    test, since under heavy damping it is small far from a minimum. When no step lowers the
    cost (the damping passes 1e16), it stops converged only if the Gauss-Newton test holds.

    Parameters
    ----------
    problem : LeastSquaresProblem
        The residuals and their linearisation.
    theta0 : ndarray, shape (P,)
        Start.
    max_evaluations : int
        Budget of residual evaluations (the start's included).
    ftol : float
        Relative predicted gain at which to stop.
    xtol : float, default 1e-10
        Relative scaled step at which to stop.

    Returns
    -------
    Outcome

    Raises
    ------
    StartOverflowError
        The normal equations overflow at ``theta0``.
    """
    import scipy.linalg

    theta = theta0.copy()
    with np.errstate(over="ignore", invalid="ignore"):  # checked below
        r, H, g = normal_equations(problem, theta)
    if not (np.all(np.isfinite(H)) and np.all(np.isfinite(g))):
        raise StartOverflowError("theta0: the normal equations overflow at the start")
    cost = float(r @ r)
    evaluations, jacobians = 1, 1
    if gauss_newton_gain(H, g) <= ftol * cost:  # already a minimum
        return Outcome(theta, evaluations, jacobians, True)
    lam, nu = 1e-3, 2.0
    scale = np.zeros(theta.size)
    while evaluations < max_evaluations:
        scale = np.maximum(scale, np.sqrt(np.diag(H)))  # never shrinks (MINPACK's lmder)
        scale[scale <= 1e-300] = 1.0
        Hs = H / scale[:, None] / scale[None, :]
        gs = g / scale
        try:
            factor = scipy.linalg.cho_factor(Hs + lam * np.eye(theta.size))
        except np.linalg.LinAlgError:  # not positive definite in floating point: damp more
            lam, nu = lam * nu, 2 * nu
            if lam > 1e16:
                return Outcome(theta, evaluations, jacobians, False)
            continue
        step_s = -scipy.linalg.cho_solve(factor, gs)
        step = step_s / scale
        predicted = -(2.0 * gs @ step_s + step_s @ Hs @ step_s)  # reduction of ||r||^2
        trial = theta + step
        r_new = problem.residual(trial)
        evaluations += 1
        with np.errstate(over="ignore"):  # a residual too large to square costs inf
            new_cost = float(r_new @ r_new) if np.all(np.isfinite(r_new)) else np.inf
        if new_cost < cost and predicted > 0:
            rho = float((cost - new_cost) / predicted)
            small_step = np.linalg.norm(step_s) <= xtol * (np.linalg.norm(scale * theta) + xtol)
            if small_step:
                return Outcome(trial, evaluations, jacobians, True)
            with np.errstate(over="ignore", invalid="ignore"):  # checked below
                linearised = normal_equations(problem, trial)
            jacobians += 1
            if not (np.all(np.isfinite(linearised[1])) and np.all(np.isfinite(linearised[2]))):
                lam, nu = lam * nu, 2 * nu  # no Jacobian there: refuse the step, damp more
                if lam > 1e16:
                    return Outcome(theta, evaluations, jacobians, False)
                continue
            theta, cost = trial, new_cost
            r, H, g = linearised
            if gauss_newton_gain(H, g) <= ftol * cost:
                return Outcome(theta, evaluations, jacobians, True)
            lam = max(lam * max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3.0), 1e-12)
            nu = 2.0
        else:
            lam, nu = lam * nu, 2 * nu
            if lam > 1e16 or not np.isfinite(lam):  # no step lowers the cost: is it a minimum?
                converged = gauss_newton_gain(H, g) <= ftol * cost
                return Outcome(theta, evaluations, jacobians, converged)
    return Outcome(theta, evaluations, jacobians, False)


def scipy_least_squares(
    problem: LeastSquaresProblem, theta0: FloatArray, max_evaluations: int, *, analytic: bool
) -> Outcome:
    """``scipy.optimize.least_squares`` (trust-region reflective), analytic or 2-point Jacobian."""
    import scipy.optimize

    def residual(theta: FloatArray) -> FloatArray:
        r = problem.residual(theta)
        return r if np.all(np.isfinite(r)) else np.full(r.size, 1e6)

    def jacobian(theta: FloatArray) -> FloatArray:
        lin = problem.linearise(theta)
        if lin is not None:
            return lin.jacobian()
        return finite_difference(problem, theta, residual(theta))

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
    return Outcome(theta, int(result.nfev), int(result.njev or 0), bool(result.success))
