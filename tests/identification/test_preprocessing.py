import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.identification.preprocessing import Trend, detrend, resample


def test_detrend_removes_a_line_exactly() -> None:
    t = np.arange(100) * 0.01
    signals = TimeSignals(
        t, np.column_stack([2.0 + 3.0 * t, np.full(100, 5.0)]), ("a", "b"), ("m", "N")
    )
    flat = detrend(signals, Trend.LINEAR)
    assert np.allclose(flat.values, 0.0, atol=1e-12)
    assert flat.names == ("a", "b")
    assert flat.units == ("m", "N")
    assert np.allclose(detrend(signals).values[:, 1], 0.0)


def test_resample_keeps_a_slow_sine_and_the_time_axis() -> None:
    t = np.arange(4000) * 1e-3
    signals = TimeSignals(t, np.sin(2 * np.pi * 5.0 * t), ("s",))
    coarse = resample(signals, 4e-3)
    assert coarse.dt == pytest.approx(4e-3)
    assert coarse.n_samples == 1000
    interior = slice(50, -50)  # away from the filter's edge transients
    expected = np.sin(2 * np.pi * 5.0 * coarse.time)
    assert np.allclose(coarse.values[interior, 0], expected[interior], atol=1e-3)
    with pytest.raises(ValidationError, match="dt: expected a positive sample time"):
        resample(signals, -1.0)
