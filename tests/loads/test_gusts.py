import math

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.loads.gusts import (
    GustDirection,
    design_amplitude,
    isa_density_ratio,
    one_minus_cosine_gust,
)


def test_design_amplitude_at_sea_level_and_107_m_is_u_ref() -> None:
    # CS 25.341(a): U_ds = U_ref F_g (H / 107)^(1/6); at H = 107 m, sea level, F_g = 1: 17.07 m/s.
    assert design_amplitude(107.0) == pytest.approx(17.07, rel=1e-12)
    assert design_amplitude(9.0) == pytest.approx(17.07 * (9.0 / 107.0) ** (1 / 6), rel=1e-12)
    # At 4572 m (15,000 ft) U_ref = 13.41 m/s EAS; ISA density ratio there is 0.6292 (ICAO table).
    assert isa_density_ratio(4572.0) == pytest.approx(0.6292, abs=2e-4)
    assert design_amplitude(107.0, 4572.0) == pytest.approx(
        13.41 / math.sqrt(isa_density_ratio(4572.0))
    )


def test_one_minus_cosine_shape() -> None:
    H, V = 10.0, 20.0  # the gust lasts 2 H / V = 1 s
    gust = one_minus_cosine_gust(H, V, duration_s=3.0, dt=0.001, amplitude_m_s=5.0, start_s=0.5)
    w = gust.channel("w")
    t = gust.time
    assert np.all(w[t < 0.5] == 0.0)
    assert np.all(w[t > 1.5 + 1e-9] == 0.0)
    peak = np.argmin(w)  # up-gust: negative in body axes (z down)
    assert t[peak] == pytest.approx(1.0, abs=1e-9)
    assert w[peak] == pytest.approx(-5.0, rel=1e-12)
    quarter = np.argmin(np.abs(t - 0.75))  # s = H / 2: U/2 (1 - cos(pi / 2)) = U / 2
    assert w[quarter] == pytest.approx(-2.5, rel=1e-9)
    down = one_minus_cosine_gust(
        H, V, duration_s=3.0, dt=0.001, amplitude_m_s=5.0, start_s=0.5, direction=GustDirection.DOWN
    )
    assert np.array_equal(down.channel("w"), -w)


def test_gust_errors() -> None:
    with pytest.raises(ValidationError, match="gradient_length: expected a positive number"):
        one_minus_cosine_gust(0.0, 20.0, duration_s=1.0, dt=0.01)
    with pytest.raises(ValidationError, match=r"altitude: expected at most 4572\.0 m"):
        design_amplitude(50.0, 6000.0)
