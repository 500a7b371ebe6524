"""Turbulence against MIL-F-8785C's formulas and spectra."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
import scipy.special

from fusevib.core.exceptions import ValidationError
from fusevib.loads.turbulence import (
    COMPONENTS,
    Severity,
    Specification,
    SpectrumModel,
    TurbulenceField,
    forming_filter,
    generate,
    low_altitude_field,
    spectrum,
)

KNOT = 1852.0 / 3600.0
SPAN_M = 3.65  # thesis Table 5 (BTE Super Hauler)


def test_parameters_at_1000_ft_reduce_to_h_and_sigma_w() -> None:
    # At h = 1000 ft, 0.177 + 0.000823 h = 1: L_u = L_v = L_w = 1000 ft, sigma_u = sigma_v = sigma_w.
    field = low_altitude_field(304.8, 30.0, Severity.MODERATE, wingspan_m=SPAN_M)
    assert field.length_u == pytest.approx(304.8, rel=1e-12)
    assert field.length_w == pytest.approx(304.8, rel=1e-12)
    assert field.sigma_w == pytest.approx(0.1 * 30 * KNOT, rel=1e-12)  # W20 = 30 kt
    assert field.sigma_u == pytest.approx(field.sigma_w, rel=1e-12)


def test_parameters_at_100_ft() -> None:
    h = 100.0  # ft
    factor = 0.177 + 0.000823 * h
    field = low_altitude_field(h * 0.3048, 20.0, Severity.SEVERE, wingspan_m=SPAN_M)
    assert field.length_u == pytest.approx(h / factor**1.2 * 0.3048, rel=1e-12)
    assert field.length_w == pytest.approx(h * 0.3048, rel=1e-12)
    assert field.sigma_w == pytest.approx(4.5 * KNOT, rel=1e-12)  # 0.1 * 45 kt
    assert field.sigma_u == pytest.approx(4.5 * KNOT / factor**0.4, rel=1e-12)
    hdbk = low_altitude_field(
        h * 0.3048,
        20.0,
        Severity.SEVERE,
        wingspan_m=SPAN_M,
        specification=Specification.MIL_HDBK_1797,
    )
    assert hdbk == field  # the two documents describe the same low-altitude turbulence


@pytest.mark.parametrize("model", list(SpectrumModel))
def test_spectra_integrate_to_the_intensities(model: SpectrumModel) -> None:
    field = low_altitude_field(60.0, 25.0, Severity.LIGHT, wingspan_m=SPAN_M, model=model)
    # The von Karman spectra integrate to sigma^2 when a = Gamma(1/3) / (sqrt(pi) Gamma(5/6))
    # = 1.338986...; the specification rounds it to 1.339, which leaves the variance short by
    # the ratio of the two.
    a_exact = scipy.special.gamma(1 / 3) / (math.sqrt(math.pi) * scipy.special.gamma(5 / 6))
    ratio = a_exact / 1.339 if model is SpectrumModel.VON_KARMAN else 1.0
    expected = {
        "u": field.sigma_u**2 * ratio,
        "v": field.sigma_v**2 * ratio,
        "w": field.sigma_w**2 * ratio,
        "p": field.sigma_p**2,
    }
    for component, variance in expected.items():
        total, _ = scipy.integrate.quad(
            lambda f, c=component: float(spectrum(field, c, np.array([f]))[0]),
            0,
            np.inf,
            limit=400,
            epsrel=1e-10,
        )
        assert total == pytest.approx(variance, rel=1e-6), component


def _third_octave_errors_db(field: TurbulenceField, signals: np.ndarray, dt: float) -> np.ndarray:
    """Welch PSD over the analytic PSD, averaged in third-octave bands from 0.5 to 25 Hz (dB)."""
    errors = []
    centres = 10.0 ** (np.arange(-3, 15) / 10.0)  # 0.50 ... 25.1 Hz
    for k, component in enumerate(COMPONENTS):
        f, measured = scipy.signal.welch(signals[:, k], fs=1.0 / dt, nperseg=2**14)
        for centre in centres:
            band = (f >= centre / 2 ** (1 / 6)) & (f < centre * 2 ** (1 / 6))
            analytic = np.mean(spectrum(field, component, f[band]))
            errors.append(10.0 * np.log10(np.mean(measured[band]) / analytic))
    return np.array(errors)


@pytest.mark.parametrize(
    ("model", "limit_db"), [(SpectrumModel.DRYDEN, 1.0), (SpectrumModel.VON_KARMAN, 1.5)]
)
def test_welch_spectra_match_the_analytic_ones(model: SpectrumModel, limit_db: float) -> None:
    field = low_altitude_field(100.0, 25.0, Severity.MODERATE, wingspan_m=SPAN_M, model=model)
    dt = 0.002  # Nyquist 250 Hz: aliasing into the 25 Hz band is below 0.05 dB
    record = generate(field, duration_s=1500.0, dt=dt, seed=8785)
    errors = _third_octave_errors_db(field, record.values, dt)
    assert np.max(np.abs(errors)) < limit_db


@pytest.mark.parametrize("model", list(SpectrumModel))
def test_intensities_within_five_percent(model: SpectrumModel) -> None:
    # 40,000 s is about 1500 integral time scales of u: the sampling error of sigma is ~1.5 %.
    field = low_altitude_field(100.0, 25.0, Severity.MODERATE, wingspan_m=SPAN_M, model=model)
    record = generate(field, duration_s=40000.0, dt=0.05, seed=1797)
    sigma = record.values.std(axis=0)
    expected = [field.sigma_u, field.sigma_v, field.sigma_w, field.sigma_p]
    assert np.allclose(sigma[:4], expected, rtol=0.05)


def test_exact_sampling_of_the_dryden_u_filter() -> None:
    # Dryden u is a first-order (Ornstein-Uhlenbeck) process with time constant T = L_u / V:
    # sampled exactly, x[k+1] = exp(-dt/T) x[k] + e with var(e) = sigma^2 (1 - exp(-2 dt/T)).
    from fusevib.loads.turbulence import _discretise

    field = low_altitude_field(50.0, 20.0, Severity.LIGHT, wingspan_m=SPAN_M)
    A, B, C = forming_filter(field)
    dt = 0.37
    Phi, Q = _discretise(A[:1, :1], B[:1, :1], dt)
    T = field.length_u / field.airspeed_m_s
    assert Phi[0, 0] == pytest.approx(math.exp(-dt / T), rel=1e-12)
    assert (C[0, 0] ** 2 * Q[0, 0]) == pytest.approx(
        field.sigma_u**2 * (1 - math.exp(-2 * dt / T)), rel=1e-10
    )


def test_rotational_components_are_correlated_as_specified() -> None:
    field = low_altitude_field(100.0, 25.0, Severity.MODERATE, wingspan_m=SPAN_M)
    record = generate(field, duration_s=600.0, dt=0.01, seed=3)
    values = {name: record.channel(name) for name in COMPONENTS}
    fs = 100.0
    _, coh_qw = scipy.signal.coherence(values["q"], values["w"], fs=fs, nperseg=1024)
    _, coh_rv = scipy.signal.coherence(values["r"], values["v"], fs=fs, nperseg=1024)
    _, coh_uv = scipy.signal.coherence(values["u"], values["v"], fs=fs, nperseg=1024)
    assert np.median(coh_qw[1:200]) > 0.99  # q is w through a filter
    assert np.median(coh_rv[1:200]) > 0.99
    assert np.median(coh_uv[1:200]) < 0.05  # independent noise channels


def test_seeded_and_validated() -> None:
    field = low_altitude_field(50.0, 20.0, Severity.LIGHT, wingspan_m=SPAN_M)
    a = generate(field, duration_s=10.0, dt=0.01, seed=5)
    b = generate(field, duration_s=10.0, dt=0.01, seed=5)
    c = generate(field, duration_s=10.0, dt=0.01, seed=6)
    assert np.array_equal(a.values, b.values)
    assert not np.array_equal(a.values, c.values)
    assert a.names == COMPONENTS
    assert a.units[:3] == ("m/s",) * 3
    with pytest.raises(ValidationError, match=r"altitude: expected 3\.048 m to 304\.8 m"):
        low_altitude_field(500.0, 20.0, Severity.LIGHT, wingspan_m=SPAN_M)
    with pytest.raises(ValidationError, match="airspeed: expected a positive number"):
        low_altitude_field(50.0, -3.0, Severity.LIGHT, wingspan_m=SPAN_M)
    with pytest.raises(ValidationError, match="seed: expected a non-negative integer"):
        generate(field, duration_s=1.0, dt=0.01, seed=-1)
    with pytest.raises(ValidationError, match="dt: expected at most the duration"):
        generate(field, duration_s=1.0, dt=2.0, seed=1)


def test_a_changing_altitude_changes_the_turbulence_without_a_jump() -> None:
    from fusevib.loads.turbulence import generate_profile

    # 30 m, a climb, then 300 m: sigma_w = 0.1 W20 at both ends, sigma_u = sigma_w /
    # (0.177 + 0.000823 h)^0.4 changes from 1.72 sigma_w to 1.00 sigma_w.
    n = 400_000
    dt = 0.05
    k = np.arange(n)
    ramp = np.clip((k - 0.45 * n) / (0.1 * n), 0.0, 1.0)
    altitude = 30.0 + 270.0 * ramp
    record = generate_profile(
        altitude, np.full(n, 25.0), Severity.MODERATE, dt=dt, seed=1, wingspan_m=SPAN_M
    )
    low = low_altitude_field(30.0, 25.0, Severity.MODERATE, wingspan_m=SPAN_M)
    high = low_altitude_field(300.0, 25.0, Severity.MODERATE, wingspan_m=SPAN_M)
    first, second = record.values[: int(0.45 * n)], record.values[int(0.55 * n) :]
    assert first[:, 0].std() == pytest.approx(low.sigma_u, rel=0.05)
    assert second[:, 0].std() == pytest.approx(high.sigma_u, rel=0.05)
    assert first[:, 2].std() == pytest.approx(low.sigma_w, rel=0.05)
    # The filter states carry across the 1000-odd changes of condition: no step during the
    # climb is out of the ordinary.
    steps = np.abs(np.diff(record.values[:, 0]))
    climb = slice(int(0.45 * n), int(0.55 * n))
    assert steps[climb].max() < 1.5 * steps[: int(0.45 * n)].max()
    with pytest.raises(ValidationError, match="airspeed: expected positive airspeeds"):
        generate_profile(
            [50.0, 60.0], [20.0, 0.0], Severity.LIGHT, dt=0.1, seed=0, wingspan_m=SPAN_M
        )
