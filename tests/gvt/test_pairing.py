"""Pairing test and model modes one-to-one by MAC."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.gvt.fe_modes import fe_modes, wing_sensor_geometry
from fusevib.gvt.modeset import ModeSet
from fusevib.gvt.pairing import pair_modes, safe_mac, shapes_at
from fusevib.io.aircraft_file import default_aircraft

LABELS = ("1+z", "2+z", "3+z")


def modes(
    freqs: list[float], shapes: list[list[float]], labels: tuple[str, ...] = LABELS
) -> ModeSet:
    """A mode set with one column per row of ``shapes``."""
    return ModeSet(np.array(freqs), np.zeros(len(freqs)), np.array(shapes).T, labels)


def test_swapped_test_mode_order_pairs_by_shape() -> None:
    config = default_aircraft()
    config = dataclasses.replace(config, wing=dataclasses.replace(config.wing, n_elements=6))
    geometry, labels = wing_sensor_geometry(config)
    model = fe_modes(config, geometry, labels, n_modes=12)
    # Model modes 8 and 9 (antisymmetric and symmetric 1st torsion, 27.96 and 28.19 Hz):
    # the test finds them in the other order, 27.9 Hz with the symmetric shape.
    picks = [1, 2, 9, 8, 10]
    test = ModeSet(
        np.array([1.6, 5.3, 27.9, 28.3, 37.0]),
        np.full(5, 0.02),
        model.mode_shapes[:, picks] * np.array([1.0, -2.0, 3.0, 1j, 0.5]),  # any scale, phase
        labels,
    )
    pairing = pair_modes(test, model)
    assert pairing.test_indices.tolist() == [0, 1, 2, 3, 4]
    assert pairing.model_indices.tolist() == picks
    np.testing.assert_allclose(pairing.mac, 1.0, rtol=0, atol=1e-12)
    f_model = model.natural_frequencies_hz[picks]
    np.testing.assert_array_equal(pairing.model_frequencies_hz, f_model)
    np.testing.assert_allclose(
        pairing.frequency_errors,
        (f_model - test.natural_frequencies_hz) / test.natural_frequencies_hz,
    )
    assert pairing.unpaired_test == ()


def test_assignment_is_one_to_one_and_maximises_the_mac_sum() -> None:
    model = modes([1.0, 2.0, 3.0], [[1, 0, 0], [1, 1, 0], [0, 0, 1]])
    test = modes([1.0, 1.1], [[1, 0.1, 0], [1, 0, 0]])
    pairing = pair_modes(test, model, min_mac=0.0, frequency_weight=0.0)
    # Both test modes look most like model mode 0; brute force over every assignment.
    matrix = pairing.mac_matrix
    best = max(itertools.permutations(range(3), 2), key=lambda p: matrix[0, p[0]] + matrix[1, p[1]])
    assert pairing.model_indices.tolist() == list(best) == [1, 0]
    # Closed form: MAC of (1, 0.1, 0) with (1, 1, 0) is 1.1^2 / (1.01 * 2).
    assert pairing.mac[0] == pytest.approx(1.1**2 / (1.01 * 2.0), rel=1e-14)
    assert pairing.mac[1] == pytest.approx(1.0, rel=1e-14)


def test_below_min_mac_a_test_mode_stays_unpaired() -> None:
    model = modes([1.0, 2.0], [[1, 0, 0], [0, 1, 0]])
    test = modes([1.0, 2.0], [[1, 0, 0], [1, 1, 1]])  # MAC 1/3 with each model mode
    pairing = pair_modes(test, model, min_mac=0.6)
    assert pairing.test_indices.tolist() == [0]
    assert pairing.unpaired_test == (1,)
    assert pairing.mac_matrix[1] == pytest.approx([1 / 3, 1 / 3], rel=1e-14)
    assert pair_modes(test, model, min_mac=0.3).n_pairs == 2


def test_frequency_breaks_a_tie_of_shapes() -> None:
    model = modes([8.9, 28.2], [[0, 0, 1], [0, 0, 1]])  # alike at these DOFs
    test = modes([28.0, 30.0], [[0, 0, 1], [0, 1, 0]])
    pairing = pair_modes(test, model, min_mac=0.6)
    assert pairing.model_indices.tolist() == [1]


def test_opposite_sense_dofs_are_negated_and_zero_shapes_have_mac_zero() -> None:
    model = modes([1.0, 2.0], [[1, 2, 3], [0, 0, 0]])
    flipped = shapes_at(model, ("1-z", "2+z", "3-z"))
    np.testing.assert_array_equal(flipped[:, 0], [-1, 2, -3])
    assert safe_mac(model.mode_shapes, model.mode_shapes)[1].tolist() == [0.0, 0.0]
    test = modes([1.0], [[-1, 2, -3]], ("1-z", "2+z", "3-z"))
    assert pair_modes(test, model).mac[0] == pytest.approx(1.0, rel=1e-14)
    with pytest.raises(ValidationError, match=r"model modes: test DOF '4\+z' is not among"):
        shapes_at(model, ("4+z",))


def test_min_mac_outside_zero_one_is_refused() -> None:
    model = modes([1.0], [[1, 0, 0]])
    with pytest.raises(ValidationError, match=r"min_mac: expected a number in \[0, 1\], got 1.5"):
        pair_modes(model, model, min_mac=1.5)
    with pytest.raises(ValidationError, match="frequency_weight: expected a non-negative"):
        pair_modes(model, model, frequency_weight=-1.0)
