import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals


def test_uniform_dt_and_select():
    t = np.arange(5) * 0.01
    s = TimeSignals(time=t, values=np.column_stack([t, 2 * t]), names=("a", "b"), units=("m", "N"))
    assert s.is_uniform
    assert s.dt == pytest.approx(0.01, rel=1e-12)
    assert s.select(["b"]).units == ("N",)
    np.testing.assert_array_equal(s.channel("b"), 2 * t)


def test_rejects_bad_time():
    with pytest.raises(ValidationError, match=r"strictly increasing samples, got time\[2\] = 1.0"):
        TimeSignals(time=[0.0, 1.0, 1.0], values=np.zeros(3))
    with pytest.raises(ValidationError, match="expected 3 samples"):
        TimeSignals(time=[0.0, 1.0, 2.0], values=np.zeros((2, 1)))
    with pytest.raises(ValidationError, match="uniformly spaced"):
        _ = TimeSignals(time=[0.0, 1.0, 3.0], values=np.zeros(3)).dt
