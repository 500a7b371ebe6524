import math

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.loads.aero import spanwise_vertical_gust, strip_lift, strips_at_nodes

SPAN, CHORD = 3.65, 0.65  # thesis Table 5


def test_uniform_up_gust_lifts_the_whole_wing() -> None:
    strips = strips_at_nodes(np.linspace(-SPAN / 2, SPAN / 2, 31), CHORD)
    assert strips.area_m2 == pytest.approx(SPAN * CHORD, rel=1e-12)
    V, rho, a, w_up = 25.0, 1.225, 2 * math.pi, 2.0
    lift = strip_lift(np.full((1, 31), -w_up), strips, airspeed_m_s=V)
    # Total: 1/2 rho V^2 S a (w / V)
    assert lift.sum() == pytest.approx(0.5 * rho * V**2 * SPAN * CHORD * a * w_up / V, rel=1e-12)


def test_rolling_gust_gives_the_closed_form_roll_moment() -> None:
    # w(y) = p y: roll moment sum(L_i y_i) -> -1/2 rho V a c p int y^2 dy = -1/2 rho V a c p b^3 / 12.
    n = 2001
    y = np.linspace(-SPAN / 2, SPAN / 2, n)
    strips = strips_at_nodes(y, CHORD)
    p = 0.1
    turbulence = TimeSignals(np.array([0.0, 0.1]), np.tile([0.0, p], (2, 1)), ("w", "p"))
    field = spanwise_vertical_gust(turbulence, y)
    lift = strip_lift(field, strips, airspeed_m_s=25.0)
    moment = float(lift[0] @ y)
    expected = -0.5 * 1.225 * 25.0 * 2 * math.pi * CHORD * p * SPAN**3 / 12
    assert moment == pytest.approx(expected, rel=1e-5)  # tributary-strip quadrature error ~ 1/n^2
    assert lift[0].sum() == pytest.approx(0.0, abs=1e-9)  # antisymmetric: no net lift


def test_strip_errors() -> None:
    with pytest.raises(ValidationError, match="strictly increasing"):
        strips_at_nodes([0.0, 0.0, 1.0], CHORD)
    strips = strips_at_nodes([0.0, 1.0], CHORD)
    with pytest.raises(ValidationError, match="gust_down_m_s: expected 2 channels"):
        strip_lift(np.zeros((5, 3)), strips, airspeed_m_s=20.0)
