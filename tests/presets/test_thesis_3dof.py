"""The thesis-3dof preset against the thesis's own printed numbers (literature values).

Thesis: R. Thomas, "Prediction of aircraft fuselage vibration", M.S. thesis, University of
North Dakota, 2015. Its numbers are rounded to 3-5 digits, hence the tolerances.
"""

import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.superposition import closed_form_response
from fusevib.core.exceptions import ValidationError
from fusevib.core.structural import StructuralModel
from fusevib.presets import (
    PRESET_NAMES,
    SineReading,
    get_preset,
    thesis_3dof,
    thesis_eq_2_26_state_space,
)


def test_registry():
    assert "thesis-3dof" in PRESET_NAMES
    with pytest.raises(
        ValidationError, match="unknown preset 'nope'; expected one of: thesis-3dof"
    ):
        get_preset("nope")
    with pytest.raises(ValidationError, match="unknown load case 'gust'"):
        thesis_3dof().load("gust")


def test_table_3_frequencies(preset):
    # Thesis Table 3, theoretical: 5.49, 18.55, 19.09 Hz.
    modal = modal_analysis(preset.model)
    np.testing.assert_allclose(modal.natural_frequencies_hz, [5.49, 18.55, 19.09], atol=0.01)


def test_generalised_forces_of_the_step(preset):
    # Thesis after Eq. 2.15: Q = X^T F = [-1.854, 2.504, -7.268] N kg^-1/2 for the step.
    modal = modal_analysis(preset.model)
    Q = modal.mode_shapes.T @ preset.load("step").forces.force_vector(preset.model.dof_labels)
    np.testing.assert_allclose(Q, [-1.854, 2.504, -7.268], atol=0.005)


def test_step_steady_states_eqs_2_19_to_2_21(preset):
    # Constant terms of Eqs. 2.19-2.21: -3.449e-4, -4.3671e-4, -5.2889e-4 m.
    x = closed_form_response(preset.model, preset.load("step"), [100.0]).values[0]
    np.testing.assert_allclose(x, [-3.449e-4, -4.3671e-4, -5.2889e-4], rtol=5e-4)


def test_sine_readings():
    assert thesis_3dof().load("sine").angular_frequency == 10.0
    text = thesis_3dof(sine_reading=SineReading.TEXT).load("sine")
    assert text.frequency_hz == pytest.approx(10.0)


def test_eq_2_26_is_not_a_symmetric_damping_model():
    system = thesis_eq_2_26_state_space()
    M = np.diag([2.0, 10.0, 2.0])
    C_implied = -M @ system.A[3:, 3:]
    K_implied = -M @ system.A[3:, :3]
    assert not np.allclose(C_implied, C_implied.T)
    with pytest.raises(ValidationError, match="C: expected a symmetric matrix"):
        StructuralModel(M=M, K=0.5 * (K_implied + K_implied.T), C=C_implied)
