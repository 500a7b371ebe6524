"""The analytic Jacobian of the refinement residuals against central finite differences."""

import numpy as np
import pytest

from fusevib.identification.pem_gradient import Problem
from fusevib.identification.pem_parameters import Layout, pole_derivatives, theta_to_A


def _problem(
    rng: np.random.Generator,
    *,
    pairs: int,
    reals: int,
    with_k: bool,
    feedthrough: bool,
    with_x0: bool,
    stable: bool,
    n_experiments: int = 1,
) -> tuple[Problem, np.ndarray]:
    """Random data and a random parameter point with stable poles (and a small K)."""
    m, p, N = 2, 2, 120
    n = 2 * pairs + reals
    layout = Layout(n, m, p, pairs, reals, feedthrough, with_k, with_x0, n_experiments, stable)
    us = [rng.standard_normal((N + 7 * e, m)) for e in range(n_experiments)]
    ys = [rng.standard_normal((N + 7 * e, p)) for e in range(n_experiments)]
    problem = Problem(
        layout,
        us,
        ys,
        y_scale=rng.uniform(0.5, 2.0, p),
        fixed_D=0.1 * rng.standard_normal((p, m)),
        fixed_x0=rng.standard_normal(n * n_experiments),
    )
    poles = []
    for _ in range(pairs):
        r, phi = rng.uniform(0.5, 0.95), rng.uniform(0.2, 2.5)
        poles += [np.log(-np.log(r)), phi] if stable else [r * np.cos(phi), r * np.sin(phi)]
    for _ in range(reals):
        z = rng.uniform(-0.9, 0.9)
        poles.append(np.arctanh(z) if stable else z)
    rest = 0.5 * rng.standard_normal(layout.size - n)
    theta = np.concatenate([poles, rest])
    if with_k:  # a small K keeps the predictor A - K C stable
        K = layout.offsets["K"]
        theta[K : K + n * p] *= 0.05
    return problem, theta


def _central_differences(problem: Problem, theta: np.ndarray) -> np.ndarray:
    columns = []
    for t in range(theta.size):
        h = 1e-6 * max(1.0, abs(theta[t]))
        up, down = theta.copy(), theta.copy()
        up[t] += h
        down[t] -= h
        columns.append((problem.residual(up) - problem.residual(down)) / (2 * h))
    return np.column_stack(columns)


CASES = [
    # pairs, reals, with_k, feedthrough, with_x0, stable, experiments
    (2, 1, False, False, True, True, 1),
    (2, 1, False, True, False, False, 1),
    (1, 2, True, False, True, True, 1),
    (2, 0, True, True, True, False, 2),
    (0, 3, True, True, False, True, 1),
    (3, 1, False, True, True, False, 2),
]


@pytest.mark.parametrize(
    ("pairs", "reals", "with_k", "feedthrough", "with_x0", "stable", "exps"), CASES
)
def test_analytic_jacobian_matches_central_differences(
    pairs: int, reals: int, with_k: bool, feedthrough: bool, with_x0: bool, stable: bool, exps: int
) -> None:
    rng = np.random.default_rng(1000 * pairs + 100 * reals + 10 * with_k + feedthrough)
    problem, theta = _problem(
        rng,
        pairs=pairs,
        reals=reals,
        with_k=with_k,
        feedthrough=feedthrough,
        with_x0=with_x0,
        stable=stable,
        n_experiments=exps,
    )
    assert problem.predictor_stable(theta)
    lin = problem.linearise(theta)
    assert lin is not None
    J = lin.jacobian()
    reference = _central_differences(problem, theta)
    assert J.shape == reference.shape == (problem.residual(theta).size, problem.layout.size)
    np.testing.assert_array_equal(lin.residual, problem.residual(theta))
    # Column by column: every parameter's sensitivity, relative to its own size.
    errors = np.linalg.norm(J - reference, axis=0) / np.linalg.norm(reference, axis=0)
    assert np.max(errors) < 1e-6


def test_normal_equations_equal_the_products_of_the_explicit_jacobian() -> None:
    rng = np.random.default_rng(7)
    problem, theta = _problem(
        rng, pairs=2, reals=1, with_k=True, feedthrough=True, with_x0=True, stable=False
    )
    lin = problem.linearise(theta)
    assert lin is not None
    J = lin.jacobian()
    H, g = lin.normal_equations()
    np.testing.assert_allclose(H, J.T @ J, rtol=0, atol=1e-11 * np.abs(J.T @ J).max())
    np.testing.assert_allclose(g, J.T @ lin.residual, rtol=0, atol=1e-11 * np.abs(g).max())


def test_an_unstable_predictor_gives_an_infinite_residual() -> None:
    rng = np.random.default_rng(8)
    problem, theta = _problem(
        rng, pairs=1, reals=1, with_k=True, feedthrough=False, with_x0=True, stable=False
    )
    theta[0] = 1.2  # the pair's real part: |a + i b| > 1 with K small
    assert not problem.predictor_stable(theta)
    assert np.all(np.isinf(problem.residual(theta)))


@pytest.mark.parametrize("far", [40.0, 1e6])
def test_stable_pole_parameters_stay_strictly_inside_the_circle_however_far(far: float) -> None:
    # tanh(40) and exp(-exp(-40)) are exactly 1.0 in floating point: without the bounds a
    # long Levenberg-Marquardt step would put a "stable" pole on the unit circle.
    theta = np.array([-far, 0.3, far, -far])  # one pair (s, phi), then two real poles
    A = theta_to_A(theta, pairs=1, reals=2, stable=True)
    moduli = np.abs(np.linalg.eigvals(A))
    assert np.all(moduli < 1.0)
    np.testing.assert_allclose(moduli, 1.0 - 1e-12, rtol=0, atol=1e-15)


@pytest.mark.parametrize("s", [-3.0, 0.5, 5.0, 800.0])
def test_pole_derivatives_match_central_differences_even_where_the_pole_is_at_zero(
    s: float,
) -> None:
    # At s = 800, r = exp(-exp(s)) is 0 and dr/ds is 0: exp(s) r used to give inf * 0 = NaN.
    theta = np.array([s, 0.7, 1.2])  # one pair (s, phi), one real pole
    h = 1e-6
    for t, (first, block) in enumerate(pole_derivatives(theta, pairs=1, reals=1, stable=True)):
        up, down = theta.copy(), theta.copy()
        up[t] += h
        down[t] -= h
        width = block.shape[0]
        window = slice(first, first + width)
        numeric = (
            theta_to_A(up, pairs=1, reals=1, stable=True)[window, window]
            - theta_to_A(down, pairs=1, reals=1, stable=True)[window, window]
        ) / (2 * h)
        assert np.all(np.isfinite(block))
        np.testing.assert_allclose(block, numeric, rtol=0, atol=1e-8)
