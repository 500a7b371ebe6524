import numpy as np
import pytest
import scipy.optimize

from fusevib.analysis.frequency import frf_full, frf_modal, frf_state_space
from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.state_space import ResponseQuantity, structural_state_space
from fusevib.core.exceptions import ValidationError
from fusevib.structure import GROUND, Dashpot, Spring, lumped_model


def test_frf_at_zero_hz_is_flexibility(preset):
    flexibility = np.linalg.inv(preset.model.K)
    cols = [0, 2]
    full = frf_full(preset.model, preset.input_dofs, [0.0])
    modal = frf_modal(modal_analysis(preset.model), preset.input_dofs, [0.0])
    np.testing.assert_allclose(full.H[0].real, flexibility[:, cols], rtol=1e-12)
    np.testing.assert_allclose(modal.H[0].real, flexibility[:, cols], rtol=1e-10)
    np.testing.assert_allclose(modal.H[0].imag, 0.0, atol=1e-20)


def test_modal_full_and_state_space_agree(preset):
    f = np.linspace(0.0, 40.0, 401)
    full = frf_full(preset.model, preset.input_dofs, f)
    modal = frf_modal(modal_analysis(preset.model), preset.input_dofs, f)
    ss = frf_state_space(structural_state_space(preset.model, preset.input_dofs), f)
    np.testing.assert_allclose(modal.H, full.H, rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(ss.H, full.H, rtol=1e-9, atol=1e-18)


def test_fuselage_frf_peaks_at_damped_frequencies(preset):
    # x2 sees modes 1 and 3 only (mode 2 has a fuselage node). With equal forces on both
    # wings, |x2/F| must peak inside the half-power band of modes 1 and 3.
    modal = modal_analysis(preset.model)
    f = np.linspace(0.5, 40.0, 79001)
    H = frf_full(preset.model, preset.input_dofs, f).H[:, 1, :].sum(axis=1)
    mag = np.abs(H)
    peaks = f[1:-1][(mag[1:-1] > mag[:-2]) & (mag[1:-1] > mag[2:])]
    assert peaks.shape == (2,)
    for peak, r in zip(peaks, (0, 2), strict=True):
        fd = modal.damped_frequencies_hz[r]
        assert abs(peak - fd) < modal.damping_ratios[r] * modal.natural_frequencies_hz[r]


def test_single_dof_receptance_and_mobility_peaks():
    # Textbook: receptance peaks at wn sqrt(1 - 2 zeta^2); mobility peaks at wn exactly.
    m, k, zeta = 1.0, (2 * np.pi * 10.0) ** 2, 0.05
    wn = np.sqrt(k / m)
    model = lumped_model(
        masses={"a": m},
        springs=[Spring("a", GROUND, k)],
        dashpots=[Dashpot("a", GROUND, 2 * zeta * wn * m)],
    )

    def peak(quantity):
        res = scipy.optimize.minimize_scalar(
            lambda f: -np.abs(frf_full(model, ["a"], [f], quantity=quantity).H[0, 0, 0]),
            bounds=(8.0, 12.0),
            method="bounded",
            options={"xatol": 1e-10},
        )
        return res.x

    assert peak(ResponseQuantity.DISPLACEMENT) == pytest.approx(
        10.0 * np.sqrt(1 - 2 * zeta**2), rel=1e-7
    )
    assert peak(ResponseQuantity.VELOCITY) == pytest.approx(10.0, rel=1e-7)
    acc = frf_full(model, ["a"], [1e3], quantity=ResponseQuantity.ACCELERATION)
    assert abs(acc.H[0, 0, 0]) == pytest.approx(1 / m, rel=1e-3)  # mass line at high frequency
    assert acc.output_units == ("m/s^2",)


def test_discrete_frf_and_errors(preset):
    from fusevib.analysis.transient import discretize

    # A ZOH equivalent keeps the DC gain exactly; well below Nyquist its FRF is the continuous
    # one times the hold's response (1 - e^{-i w T}) / (i w T), up to aliasing ~ (f T)^2.
    T = 1e-4
    continuous = structural_state_space(preset.model, preset.input_dofs)
    discrete = discretize(continuous, T)
    f = np.array([0.0, 5.0, 20.0])
    w = 2 * np.pi * f[1:]
    hold = (1 - np.exp(-1j * w * T)) / (1j * w * T)
    Hd, Hc = frf_state_space(discrete, f).H, frf_state_space(continuous, f).H
    np.testing.assert_allclose(Hd[0], Hc[0], rtol=1e-9)
    np.testing.assert_allclose(Hd[1:], Hc[1:] * hold[:, None, None], rtol=1e-4)
    with pytest.raises(ValidationError, match="Nyquist"):
        frf_state_space(discrete, [6000.0])
    with pytest.raises(ValidationError, match="frequencies >= 0 Hz"):
        frf_full(preset.model, preset.input_dofs, [-1.0])


def test_frf_quantity_names_the_response_it_measures():
    from fusevib.analysis.frequency import FrfQuantity

    assert [q.value for q in FrfQuantity] == ["receptance", "mobility", "accelerance"]
    assert [q.response_quantity for q in FrfQuantity] == list(ResponseQuantity)


@pytest.mark.parametrize(
    ("name", "power", "unit"),
    [("receptance", 0, "m"), ("mobility", 1, "m/s"), ("accelerance", 2, "m/s^2")],
)
def test_state_space_frf_of_each_quantity_is_the_time_derivative(preset, name, power, unit):
    from fusevib.analysis.frequency import FrfQuantity

    quantity = FrfQuantity(name)
    f = np.linspace(0.0, 40.0, 81)
    system = structural_state_space(preset.model, preset.input_dofs)
    receptance = frf_state_space(system, f).H
    result = frf_state_space(system, f, quantity=quantity)
    # (i omega)^n H: the n-th time derivative of the displacement per force.
    np.testing.assert_allclose(result.H, receptance * (2j * np.pi * f[:, None, None]) ** power)
    full = frf_full(preset.model, preset.input_dofs, f, quantity=quantity)
    np.testing.assert_allclose(result.H, full.H, rtol=1e-9, atol=1e-18 * (2 * np.pi * 40) ** power)
    assert result.output_names == system.output_names  # the model's names, whatever the quantity
    assert result.output_units == (unit,) * 3
    by_response = frf_state_space(system, f, quantity=quantity.response_quantity)
    np.testing.assert_array_equal(by_response.H, result.H)
