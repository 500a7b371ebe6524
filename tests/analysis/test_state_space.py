import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.state_space import ResponseQuantity, structural_state_space
from fusevib.core.exceptions import ValidationError


def test_poles_are_the_damped_modes(preset):
    modal = modal_analysis(preset.model)
    system = structural_state_space(preset.model, preset.input_dofs)
    poles = system.poles()
    upper = np.sort_complex(poles[poles.imag > 0])
    expected = (
        -modal.damping_ratios * modal.natural_frequencies_rad_s
        + 1j * modal.damped_frequencies_rad_s
    )
    np.testing.assert_allclose(upper, np.sort_complex(expected), rtol=1e-10)


def test_layout_follows_thesis_eq_2_26(preset):
    system = structural_state_space(preset.model, preset.input_dofs, output_dofs=["x2"])
    # B has 1/m1 on v_x1 for input 1 and 1/m3 on v_x3 for input 2 (thesis B: 0.5).
    np.testing.assert_array_equal(system.B[3:], [[0.5, 0.0], [0.0, 0.0], [0.0, 0.5]])
    np.testing.assert_array_equal(system.C, [[0, 1, 0, 0, 0, 0]])
    # Stiffness rows as printed in Eq. 2.26 (-13584.75, 5001, 1000.2, -2000.4).
    np.testing.assert_allclose(system.A[3, :3], [-13584.75, 5001.0, 0.0])
    np.testing.assert_allclose(system.A[4, :3], [1000.2, -2000.4, 1000.2])
    assert system.input_names == ("F_x1", "F_x3")
    assert system.output_units == ("m",)


def test_acceleration_output_has_feedthrough(preset):
    system = structural_state_space(preset.model, ["x1"], quantity=ResponseQuantity.ACCELERATION)
    assert system.D[0, 0] == pytest.approx(0.5)
    assert system.output_names[0] == "x1_acc"
    assert system.output_units[0] == "m/s^2"


def test_unknown_dofs(preset):
    with pytest.raises(ValidationError, match="input_dofs: unknown name 'wing'"):
        structural_state_space(preset.model, ["wing"])
    with pytest.raises(ValidationError, match="input_dofs: expected a non-empty sequence"):
        structural_state_space(preset.model, "x1")
