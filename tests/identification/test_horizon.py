import numpy as np
import pytest

from fusevib.identification.experiments import as_experiments
from fusevib.identification.horizon import arx_aic_order


def _arx2(rng: np.random.Generator, n_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """y[k] = 1.5 y[k-1] - 0.7 y[k-2] + u[k-1] + 0.5 u[k-2] + e[k]: an ARX(2, 2) process."""
    u = rng.standard_normal(n_samples)
    e = 0.1 * rng.standard_normal(n_samples)
    y = np.zeros(n_samples)
    for k in range(2, n_samples):
        y[k] = 1.5 * y[k - 1] - 0.7 * y[k - 2] + u[k - 1] + 0.5 * u[k - 2] + e[k]
    return u[:, None], y[:, None]


def test_aic_picks_the_order_of_a_true_arx_process(rng: np.random.Generator) -> None:
    u, y = _arx2(rng, 20000)
    order, aic = arx_aic_order(as_experiments(u, y), 10, feedthrough=False)
    assert order == 2
    assert aic.shape == (10,)


def test_residuals_from_the_cholesky_factor_equal_a_direct_least_squares_fit(
    rng: np.random.Generator,
) -> None:
    # AIC(s) = N log(sigma_s^2) + 2 d_s: recover sigma_3^2 and compare with numpy's lstsq.
    u, y = _arx2(rng, 3000)
    data = as_experiments(u, y)
    max_order, s = 6, 3
    _, aic = arx_aic_order(data, max_order, feedthrough=False)
    us, ys = data.u[0][:, 0], data.y[0][:, 0]
    rows = range(max_order, us.size)
    regressor = np.array(
        [[v for lag in range(1, s + 1) for v in (us[k - lag], ys[k - lag])] for k in rows]
    )
    target = ys[max_order:]
    residual = target - regressor @ np.linalg.lstsq(regressor, target, rcond=None)[0]
    n_rows = target.size
    expected = n_rows * np.log(residual @ residual / n_rows) + 2 * 2 * s
    assert aic[s - 1] == pytest.approx(expected, rel=1e-9)
