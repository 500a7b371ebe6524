"""The refinement's Levenberg-Marquardt solver on literature test problems with known minima.

The problems and their published minima are from Moré, Garbow & Hillstrom, "Testing
unconstrained optimization software", ACM Trans. Math. Software 7 (1981) 17-41: problems 6
(Jennrich & Sampson at m = 10), 8 (Bard), 10 (Meyer), 15 (Kowalik & Osborne) and 16 (Brown &
Dennis at m = 20), each from its standard start. The minima are published to six
significant figures; the full-precision reference is MINPACK's ``lmder`` (through
``scipy.optimize.least_squares(method="lm")``) run to round-off, an independent
implementation.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import scipy.optimize

from fusevib.identification.pem_solvers import (
    Linearised,
    StartOverflowError,
    finite_difference,
    gauss_newton_gain,
    levenberg_marquardt,
)

Residual = Callable[[np.ndarray], np.ndarray]

_BARD_Y = np.array(
    [0.14, 0.18, 0.22, 0.25, 0.29, 0.32, 0.35, 0.39, 0.37, 0.58, 0.73, 0.96, 1.34, 2.10, 4.39]
)
_MEYER_Y = np.array(
    [34780, 28610, 23650, 19630, 16370, 13720, 11540, 9744, 8261, 7030, 6005, 5147, 4427, 3820,
     3307, 2872.0]
)  # fmt: skip
_KO_U = np.array([4, 2, 1, 0.5, 0.25, 0.167, 0.125, 0.1, 0.0833, 0.0714, 0.0625])
_KO_Y = np.array(
    [0.1957, 0.1947, 0.1735, 0.16, 0.0844, 0.0627, 0.0456, 0.0342, 0.0323, 0.0235, 0.0246]
)


def _bard(x: np.ndarray) -> np.ndarray:
    u = np.arange(1.0, 16.0)
    v = 16.0 - u
    return _BARD_Y - (x[0] + u / (v * x[1] + np.minimum(u, v) * x[2]))


def _meyer(x: np.ndarray) -> np.ndarray:
    t = 45.0 + 5.0 * np.arange(1, 17)
    return x[0] * np.exp(x[1] / (t + x[2])) - _MEYER_Y


def _jennrich_sampson(x: np.ndarray) -> np.ndarray:
    i = np.arange(1.0, 11.0)
    return 2.0 + 2.0 * i - (np.exp(i * x[0]) + np.exp(i * x[1]))


def _kowalik_osborne(x: np.ndarray) -> np.ndarray:
    u = _KO_U
    return _KO_Y - x[0] * (u**2 + u * x[1]) / (u**2 + u * x[2] + x[3])


def _brown_dennis(x: np.ndarray) -> np.ndarray:
    t = np.arange(1.0, 21.0) / 5.0
    return (x[0] + t * x[1] - np.exp(t)) ** 2 + (x[2] + x[3] * np.sin(t) - np.cos(t)) ** 2


#: name: (residual, standard start, published minimum of ||r||^2)
PROBLEMS: dict[str, tuple[Residual, list[float], float]] = {
    "Bard": (_bard, [1.0, 1.0, 1.0], 8.21487e-3),
    "Meyer": (_meyer, [0.02, 4000.0, 250.0], 87.9458),
    "Jennrich-Sampson": (_jennrich_sampson, [0.3, 0.4], 124.362),
    "Kowalik-Osborne": (_kowalik_osborne, [0.25, 0.39, 0.415, 0.39], 3.07505e-4),
    "Brown-Dennis": (_brown_dennis, [25.0, 5.0, -5.0, -1.0], 85822.2),
}


class _Problem:
    """A residual function with no analytic Jacobian (the solver takes forward differences)."""

    def __init__(self, f: Residual) -> None:
        self.f = f

    def residual(self, theta: np.ndarray) -> np.ndarray:
        return self.f(theta)

    def linearise(self, theta: np.ndarray) -> Linearised | None:
        return None


@pytest.mark.parametrize("name", list(PROBLEMS))
def test_levenberg_marquardt_reaches_the_published_minimum(name: str) -> None:
    f, start, published = PROBLEMS[name]
    reference = scipy.optimize.least_squares(
        f, start, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15
    )
    best = float(np.sum(reference.fun**2))
    assert abs(best - published) <= 1e-5 * published  # the six figures MGH print, truncated
    outcome = levenberg_marquardt(_Problem(f), np.array(start), 2000, ftol=1e-12)
    cost = float(np.sum(f(outcome.theta) ** 2))
    assert outcome.converged
    assert abs(cost - best) <= 1e-10 * best
    # At the default tolerance the stop is first-order: the Gauss-Newton step promises less
    # than 1e-4 of the cost, so the cost is within a small multiple of that of the minimum.
    loose = levenberg_marquardt(_Problem(f), np.array(start), 2000, ftol=1e-4)
    cost = float(np.sum(f(loose.theta) ** 2))
    assert loose.converged
    assert best <= cost <= best * (1.0 + 1e-3)


def test_gauss_newton_gain_is_the_residual_projected_on_the_jacobian_range() -> None:
    rng = np.random.default_rng(5)
    J = rng.standard_normal((40, 6)) * np.logspace(0, 5, 6)  # badly scaled columns
    J[:, 5] = J[:, 0] + J[:, 1]  # and a direction the data do not determine
    r = rng.standard_normal(40)
    Q, _ = np.linalg.qr(J[:, :5])  # the range of J is that of its first five columns
    expected = float(np.sum((Q.T @ r) ** 2))
    assert gauss_newton_gain(J.T @ J, J.T @ r) == pytest.approx(expected, rel=1e-9)
    assert gauss_newton_gain(J.T @ J, J.T @ (r - Q @ (Q.T @ r))) < 1e-12 * expected


def test_forward_differences_match_the_jacobian_of_a_closed_form() -> None:
    x = np.array([0.3, 0.4])
    i = np.arange(1.0, 11.0)
    exact = -np.column_stack([i * np.exp(i * x[0]), i * np.exp(i * x[1])])
    J = finite_difference(_Problem(_jennrich_sampson), x, _jennrich_sampson(x))
    np.testing.assert_allclose(J, exact, rtol=1e-5)


def test_a_start_at_the_minimum_stops_at_once() -> None:
    f, start, _ = PROBLEMS["Bard"]
    reference = scipy.optimize.least_squares(
        f, start, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15
    )
    outcome = levenberg_marquardt(_Problem(f), reference.x, 100, ftol=1e-8)
    assert outcome.converged
    assert outcome.evaluations == 1
    np.testing.assert_array_equal(outcome.theta, reference.x)


def test_a_start_whose_normal_equations_overflow_is_refused() -> None:
    with pytest.raises(StartOverflowError, match="theta0: the normal equations overflow"):
        levenberg_marquardt(_Problem(lambda x: np.exp(x) * 1e300), np.array([800.0]), 10, ftol=1e-4)
