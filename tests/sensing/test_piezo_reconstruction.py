"""Patch law and reconstruction against closed-form Euler-Bernoulli beams (thesis Ch. 4 cases)."""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.sensing.electronics import MeasurementChain
from fusevib.sensing.piezo import PatchLayout, patch_voltages
from fusevib.sensing.reconstruction import Boundary, Method, reconstruct


def cantilever_tip_load(
    x: np.ndarray, L: float, P: float, EI: float
) -> tuple[np.ndarray, np.ndarray]:
    """w = P x^2 (3L - x) / (6 EI), w' = P x (2L - x) / (2 EI) (Gere & Timoshenko)."""
    return P * x**2 * (3 * L - x) / (6 * EI), P * x * (2 * L - x) / (2 * EI)


def clamped_clamped_centre_load(
    x: np.ndarray, L: float, P: float, EI: float
) -> tuple[np.ndarray, np.ndarray]:
    """w = P x^2 (3L - 4x) / (48 EI) on the first half, mirrored (w_max = P L^3 / (192 EI))."""
    left = np.minimum(x, L - x)
    w = P * left**2 * (3 * L - 4 * left) / (48 * EI)
    slope = P * (6 * L * left - 12 * left**2) / (48 * EI) * np.where(x <= L / 2, 1.0, -1.0)
    return w, slope


def test_voltage_law_is_the_slope_change() -> None:
    # One patch from 0.2 to 0.5 m on w = x^3: w'(0.5) - w'(0.2) = 3 (0.25 - 0.04) = 0.63 rad.
    layout = PatchLayout([0.2], [0.5], [0.4e9], [2e-3], [0.02])
    phi = patch_voltages(np.array([[[3 * 0.04, 3 * 0.25]]]), layout)
    r = (0.02 + 2e-3) / 2
    assert phi[0, 0] == pytest.approx(-(0.4e9 * 2e-3 * r / 0.3) * 0.63, rel=1e-12)


@pytest.mark.parametrize("n_patches", [10, 30, 100])
def test_cantilever_is_rebuilt_to_second_order(n_patches: int) -> None:
    L, P, EI = 1.651, 750.0, 1.0e4  # the thesis's wing length and load
    layout = PatchLayout.uniform(0.0, L, n_patches, h_b=20.6961e-3)
    w, slope = cantilever_tip_load(layout.boundaries, L, P, EI)
    rebuilt = reconstruct(patch_voltages(slope[None, :], layout), layout)
    # Trapezoidal integration of a quadratic slope: tip error = (l / L)^2 / 4 of the tip deflection.
    assert np.allclose(rebuilt.slope[0], slope, rtol=1e-12, atol=1e-15)
    assert rebuilt.deflection[0, -1] == pytest.approx(w[-1] * (1 - 0.25 / n_patches**2), rel=1e-9)


def test_thesis_equation_reads_slope_changes_as_slopes() -> None:
    L, P, EI = 1.651, 750.0, 1.0e4
    layout = PatchLayout.uniform(0.0, L, 30, h_b=20.6961e-3)
    w, slope = cantilever_tip_load(layout.boundaries, L, P, EI)
    thesis = reconstruct(patch_voltages(slope[None, :], layout), layout, method=Method.THESIS)
    # Eq. 4.6 returns sum of slope changes = the slope curve (scaled by (h_b + h_s) / h_b, since
    # h_s^2 << h_s h_b h31), not the deflection: its shape is wrong (linear, not quadratic, at the root).
    scale = (20.6961e-3 + 2e-3) / 20.6961e-3
    expected = np.concatenate([[0.0], slope[1:]]) * scale * (1 / (1 + 2e-3 / (20.6961e-3 * 0.4e9)))
    assert np.allclose(thesis.deflection[0], expected, rtol=1e-9)
    assert abs(thesis.deflection[0, 1] / w[1]) > 10  # near the root it is far off


def test_clamped_clamped_steel_beam_of_table_9() -> None:
    L, b, h, E, P = 2.5, 0.115, 0.115, 2e11, 5000.0  # thesis Table 9, 5000 N at mid-span
    EI = E * b * h**3 / 12
    layout = PatchLayout.uniform(0.0, L, 25, h_b=h)
    w, slope = clamped_clamped_centre_load(layout.boundaries, L, P, EI)
    rebuilt = reconstruct(
        patch_voltages(slope[None, :], layout), layout, boundary=Boundary.CLAMPED_CLAMPED
    )
    w_max = P * L**3 / (192 * EI)
    assert w.max() < w_max  # no boundary at mid-span with 25 patches
    assert rebuilt.deflection[0, 0] == 0.0
    assert rebuilt.deflection[0, -1] == pytest.approx(0.0, abs=1e-18)
    assert rebuilt.slope[0, -1] == pytest.approx(0.0, abs=1e-15)
    # Trapezoidal error of the piecewise-quadratic slope: about 4 (l / L)^2 = 0.64 % of w_max.
    assert np.max(np.abs(rebuilt.deflection[0] - w)) < 0.007 * w_max


def test_measurement_chain() -> None:
    u = np.ones((200, 1))  # a step of 1 V at t = 0
    dt, tau = 0.01, 0.3
    y = MeasurementChain(time_constant_s=tau).apply(u, dt)
    assert np.allclose(y[:, 0], np.exp(-np.arange(200) * dt / tau), rtol=1e-12)
    adc = MeasurementChain(full_scale_v=1.0, bits=3).apply(np.array([[0.3], [2.0], [-0.06]]), dt)
    assert adc[:, 0].tolist() == [0.25, 1.0, -0.0]  # LSB 0.25 V; saturation at 1 V
    noisy = MeasurementChain(noise_rms_v=0.1, seed=3).apply(np.zeros((20000, 1)), dt)
    assert noisy.std() == pytest.approx(0.1, rel=0.03)
    assert np.array_equal(
        noisy, MeasurementChain(noise_rms_v=0.1, seed=3).apply(np.zeros((20000, 1)), dt)
    )
    with pytest.raises(ValidationError, match="bits: quantisation needs full_scale_v"):
        MeasurementChain(bits=12).apply(u, dt)


def test_layout_errors() -> None:
    with pytest.raises(ValidationError, match="patch 1: expected x_end > x_start"):
        PatchLayout([0.5], [0.5], [1.0], [1.0], [1.0])
    with pytest.raises(ValidationError, match="patch 2: overlaps patch 1"):
        PatchLayout([0.0, 0.4], [0.5, 0.9], [1.0], [1.0], [1.0])
    gapped = PatchLayout([0.0, 0.6], [0.5, 0.9], [1.0], [1.0], [1.0])
    with pytest.raises(ValidationError, match="leave a gap"):
        reconstruct(np.zeros((1, 2)), gapped)


def test_patch_capacitance_is_the_parallel_plate_value() -> None:
    import scipy.constants

    from fusevib.sensing.piezo import patch_capacitance

    layout = PatchLayout.uniform(0.0, 1.651, 30, h_b=0.02)
    # eps0 eps33 A / h_s with the thesis's film (Table 10: eps33 = 7.6; Table 9: h_s = 2 mm),
    # a 55 mm x 0.2 m electrode: 0.37 nF.
    expected = scipy.constants.epsilon_0 * 7.6 * (1.651 / 30) * 0.2 / 2e-3
    assert np.allclose(patch_capacitance(layout, 0.2), expected, rtol=1e-9)
    with pytest.raises(ValidationError, match="width_m"):
        patch_capacitance(layout, -1.0)
