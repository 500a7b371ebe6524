"""The FE aircraft's FRF to 1 N on each wing, spread over its load points."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fusevib.analysis.aircraft_response import aircraft_state_space, wing_resultant_frf
from fusevib.analysis.frequency import FrequencyResponse, FrfQuantity, frf_state_space
from fusevib.core.exceptions import ValidationError
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.fe.aircraft_model import build_aircraft


def test_each_wing_column_is_the_mean_of_its_five_point_columns() -> None:
    base = default_aircraft()
    config = dataclasses.replace(base, wing=dataclasses.replace(base.wing, n_elements=10))
    system = aircraft_state_space(build_aircraft(config), n_modes=20)
    points = frf_state_space(system, np.linspace(0.0, 40.0, 41), quantity=FrfQuantity.MOBILITY)
    wings = wing_resultant_frf(points)
    assert wings.input_names == ("F_right_wing", "F_left_wing")
    assert wings.input_units == ("N", "N")
    assert wings.output_names == points.output_names
    assert wings.output_units == points.output_units
    assert wings.H.shape == (41, points.H.shape[1], 2)
    # 1 N on a wing is 0.2 N at each of its five points: the mean of their five FRFs.
    right = [j for j, name in enumerate(points.input_names) if name.startswith("F_R")]
    left = [j for j, name in enumerate(points.input_names) if name.startswith("F_L")]
    assert len(right) == len(left) == 5
    expected_right = sum(points.H[:, :, j] for j in right) / 5.0
    expected_left = sum(points.H[:, :, j] for j in left) / 5.0
    np.testing.assert_allclose(wings.H[:, :, 0], expected_right, rtol=1e-13, atol=0.0)
    np.testing.assert_allclose(wings.H[:, :, 1], expected_left, rtol=1e-13, atol=0.0)


def test_wing_resultant_needs_the_load_point_inputs() -> None:
    other = FrequencyResponse(
        frequencies_hz=np.array([1.0]),
        H=np.ones((1, 1, 2), dtype=complex),
        output_names=("x",),
        input_names=("F_x1", "F_x3"),
    )
    with pytest.raises(ValidationError, match=r"^response: expected inputs F_R<k> and F_L<k>"):
        wing_resultant_frf(other)
