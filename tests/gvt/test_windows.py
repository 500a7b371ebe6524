"""Windows for FRF estimation: closed forms, pyFRF's definitions, the exponential window's damping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.gvt.windows import Window, WindowKind


def _pyfrf_window(length: int, spec: str) -> np.ndarray:
    """pyFRF's own window of the same name (an independent implementation)."""
    import pyFRF

    frf = pyFRF.FRF.__new__(pyFRF.FRF)  # the method reads no state
    window, _ = frf._get_window_sub(length, spec)
    return np.asarray(window)


def test_hann_is_the_periodic_closed_form() -> None:
    n = 64
    k = np.arange(n)
    np.testing.assert_allclose(
        Window.hann().samples(n), 0.5 * (1.0 - np.cos(2.0 * np.pi * k / n)), atol=1e-15
    )


def test_force_window_keeps_the_first_fraction_as_pyfrf_defines_it() -> None:
    w = Window.force(0.01).samples(25_600)
    assert w[:256].sum() == 256.0
    assert not w[256:].any()
    np.testing.assert_array_equal(w, _pyfrf_window(25_600, "force:0.01"))


def test_exponential_window_falls_to_its_end_value_as_pyfrf_defines_it() -> None:
    n = 1000
    w = Window.exponential(0.05).samples(n)
    np.testing.assert_allclose(w, np.exp(np.log(0.05) * np.arange(n) / (n - 1)), rtol=1e-14)
    assert w[-1] == pytest.approx(0.05, rel=1e-14)
    np.testing.assert_allclose(w, _pyfrf_window(n, "exponential:0.05"), rtol=1e-14)


def test_exponential_window_added_damping_and_its_exact_correction() -> None:
    window = Window.exponential(0.01)
    n, dt = 25_600, 1.0 / 25_600
    tau = window.time_constant_s(n, dt)
    assert tau == pytest.approx((n - 1) * dt / math.log(100.0), rel=1e-15)
    zeta, fn = np.array([0.002, 0.01]), np.array([52.0, 142.0])
    # The windowed decay exp(-zeta w t) exp(-t/tau) is that of the pole shifted by -1/tau:
    omega = 2.0 * np.pi * fn
    sigma = zeta * omega + 1.0 / tau
    omega_d = omega * np.sqrt(1.0 - zeta**2)
    measured_zeta = sigma / np.hypot(sigma, omega_d)
    measured_fn = np.hypot(sigma, omega_d) / (2.0 * np.pi)
    added = window.added_damping_ratio(fn, n, dt)
    np.testing.assert_allclose(added, 1.0 / (omega * tau), rtol=1e-15)
    # first order in zeta: measured - true = 1 / (omega tau), to O(zeta^2 + added^2)
    np.testing.assert_allclose(measured_zeta - zeta, added, rtol=2e-3)
    back_zeta, back_fn = window.corrected_damping_ratio(measured_zeta, measured_fn, n, dt)
    np.testing.assert_allclose(back_zeta, zeta, rtol=1e-10)
    np.testing.assert_allclose(back_fn, fn, rtol=1e-12)
    # no damping added by the other windows
    assert not Window.hann().added_damping_ratio(fn, n, dt).any()


def test_bad_window_parameters_are_refused() -> None:
    with pytest.raises(ValidationError, match="force_fraction"):
        Window.force(0.0)
    with pytest.raises(ValidationError, match="end_value"):
        Window.exponential(1.5)
    with pytest.raises(ValidationError, match="kind"):
        Window("hann")  # type: ignore[arg-type]
    with pytest.raises(ValidationError, match="n_samples"):
        Window.hann().samples(1)
    assert Window().kind is WindowKind.RECTANGULAR
