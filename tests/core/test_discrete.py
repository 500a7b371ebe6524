"""The discrete-time kernel: exact on a closed form, and a clear error when it diverges."""

import numpy as np
import pytest

from fusevib.core.discrete import discrete_response
from fusevib.core.exceptions import ModelError
from fusevib.core.statespace import StateSpaceModel


def _first_order(a):
    return StateSpaceModel(A=[[a]], B=[[1.0]], C=[[1.0]], D=[[0.0]], dt=1.0)


def test_geometric_impulse_response():
    u = np.zeros((50, 1))
    u[0] = 1.0
    y, _ = discrete_response(_first_order(0.9), u)
    np.testing.assert_allclose(y[1:, 0], 0.9 ** np.arange(49), rtol=1e-12)


def test_unstable_model_is_named_unstable():
    # 1.5**k overflows float64 near k = log(1.8e308) / log(1.5) = 1750
    with pytest.raises(
        ModelError, match=r"model is unstable \(its largest pole has \|z\| = 1\.5 > 1\)"
    ):
        discrete_response(_first_order(1.5), np.ones((5000, 1)))


def test_short_record_of_an_unstable_model_is_simulated():
    y, _ = discrete_response(_first_order(1.5), np.r_[[[1.0]], np.zeros((9, 1))])
    np.testing.assert_allclose(y[1:, 0], 1.5 ** np.arange(9), rtol=1e-12)


def test_overflow_of_a_stable_model_names_the_inputs():
    # x[k] = 2e308 (1 - 0.5**k): 1e308, 1.5e308, 1.75e308, then 1.875e308 > 1.797e308 at k = 4
    with pytest.raises(
        ModelError, match="overflows at sample 5 of 10 although the model is stable"
    ):
        discrete_response(_first_order(0.5), np.full((10, 1), 1e308))
