import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.identification.metrics import fit_percent


def test_fit_percent_definition(rng: np.random.Generator) -> None:
    y = rng.standard_normal((500, 2)) + np.array([3.0, -1.0])
    assert np.allclose(fit_percent(y, y), 100.0)
    assert np.allclose(fit_percent(y, np.broadcast_to(y.mean(axis=0), y.shape)), 0.0)
    # An error of a known size: 100 (1 - ||e|| / ||y - mean||), computed by hand.
    error = 0.1 * rng.standard_normal((500, 2))
    spread = np.sqrt(np.sum((y - y.mean(axis=0)) ** 2, axis=0))
    expected = 100.0 * (1.0 - np.sqrt(np.sum(error**2, axis=0)) / spread)
    assert np.allclose(fit_percent(y, y + error), expected, rtol=1e-13)
    assert fit_percent(y, -y)[0] < 0.0


def test_fit_percent_errors() -> None:
    with pytest.raises(ValidationError, match="output column 1 is constant"):
        fit_percent(np.column_stack([np.arange(5.0), np.ones(5)]), np.zeros((5, 2)))
    with pytest.raises(ValidationError, match="y_hat: expected 5 samples like y, got 4"):
        fit_percent(np.arange(5.0), np.arange(4.0))
