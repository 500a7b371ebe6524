import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.gvt import ModeSet, dof_label, mac, parse_dof_label


def test_dof_labels_round_trip_every_direction():
    for direction in (*range(1, 7), *range(-6, 0)):
        assert parse_dof_label(dof_label(17, direction)) == (17, direction)
    assert dof_label(12, 3) == "12+z"
    assert dof_label(3, -4) == "3-rx"


@pytest.mark.parametrize(
    ("node", "direction", "match"), [(-1, 3, "node"), (1, 7, "direction"), (1, 0, "direction")]
)
def test_dof_label_rejects_bad_codes(node, direction, match):
    with pytest.raises(ValidationError, match=match):
        dof_label(node, direction)


def test_parse_rejects_a_label_without_an_axis():
    with pytest.raises(ValidationError, match="'12z'"):
        parse_dof_label("12z")


def test_mac_is_one_for_scaled_complex_copies_and_zero_for_orthogonal():
    rng = np.random.default_rng(0)
    q, _ = np.linalg.qr(rng.standard_normal((8, 3)))
    scaled = q * np.array([2.0, -0.5j, 3.0 * np.exp(0.7j)])
    m = mac(q, scaled)
    np.testing.assert_allclose(m, np.eye(3), atol=1e-14)


def test_mac_of_two_known_vectors_matches_the_closed_form():
    a = np.array([1.0, 0.0])
    b = np.array([1.0, 1.0])
    # cos^2 of 45 degrees
    np.testing.assert_allclose(mac(a, b), [[0.5]], rtol=1e-15)


def test_mac_names_the_argument_with_the_wrong_dof_count():
    with pytest.raises(ValidationError, match="shapes_b: expected 3 DOFs"):
        mac(np.ones((3, 2)), np.ones((4, 2)))
    with pytest.raises(ValidationError, match="shapes_a: mode 1 is zero"):
        mac(np.array([[1.0, 0.0], [1.0, 0.0]]), np.ones((2, 1)))


def test_modeset_checks_its_fields():
    ms = ModeSet(np.array([1.0, 2.0]), np.array([0.01, 0.02]), np.eye(2), ("1+z", "2+z"))
    assert ms.n_modes == 2
    np.testing.assert_array_equal(ms.at(["2+z"]), [[0.0, 1.0]])
    with pytest.raises(ValidationError, match="ascending"):
        ModeSet(np.array([2.0, 1.0]), np.array([0.01, 0.02]), np.eye(2), ("1+z", "2+z"))
    with pytest.raises(ValidationError, match="natural_frequencies_hz: expected 2 values"):
        ModeSet(np.array([1.0]), np.array([0.01]), np.eye(2), ("1+z", "2+z"))
    with pytest.raises(ValidationError, match="'9\\+z' is not among"):
        ms.at(["9+z"])
