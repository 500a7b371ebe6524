"""The FE aircraft's modes at a test's DOFs: node placement, rigid offsets, numbering."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.core.exceptions import ValidationError
from fusevib.gvt.fe_modes import (
    SensorGeometry,
    fe_modes,
    observation_matrix,
    wing_sensor_geometry,
)
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.aircraft import AircraftConfig, SupportKind
from fusevib.structure.fe.aircraft_model import build_aircraft


def small() -> AircraftConfig:
    """The default aircraft with 6 elements a wing."""
    config = default_aircraft()
    return dataclasses.replace(config, wing=dataclasses.replace(config.wing, n_elements=6))


def test_points_follow_their_fe_node_rigidly() -> None:
    config = small()
    model = build_aircraft(config)
    modal = modal_analysis(model.structural, n_modes=12)
    phi = modal.mode_shapes
    index = {label: i for i, label in enumerate(model.structural.dof_labels)}
    tip = model.node_positions["R6"]
    c, L, w, h = config.wing.chord, config.fuselage.length, config.fuselage.width, 0.0
    geometry = SensorGeometry(
        np.array([7, 8, 9]),
        np.array(
            [
                tip + np.array([c / 2, 0.0, 0.0]),
                [L / 4, -w / 4, h],
                tip + np.array([0.0, 0.0, 0.01]),
            ]
        ),
    )
    labels = ("7+z", "8+z", "9-x")
    modes = fe_modes(config, geometry, labels, n_modes=12)
    np.testing.assert_array_equal(modes.natural_frequencies_hz, modal.natural_frequencies_hz)
    # Leading edge of the right tip: u_z = w - (c/2) theta_y.
    expected_7 = phi[index["R6.uz"]] - c / 2 * phi[index["R6.ry"]]
    # A fuselage point (x, y, 0): u_z = u_z,F + y theta_x,F - x theta_y,F.
    expected_8 = phi[index["F.uz"]] + (-w / 4) * phi[index["F.rx"]] - (L / 4) * phi[index["F.ry"]]
    # 1 cm above the tip, measured in -x: -(u_x + z theta_y) with z = 0.01.
    expected_9 = -(phi[index["R6.ux"]] + 0.01 * phi[index["R6.ry"]])
    np.testing.assert_allclose(modes.mode_shapes[0].real, expected_7, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(modes.mode_shapes[1].real, expected_8, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(modes.mode_shapes[2].real, expected_9, rtol=1e-13, atol=1e-15)
    np.testing.assert_array_equal(modes.mode_shapes.imag, 0.0)
    np.testing.assert_array_equal(
        modes.damping_ratios, config.damping_ratios(modal.natural_frequencies_rad_s)
    )


def test_elastic_axis_sensors_do_not_see_wing_torsion() -> None:
    config = small()
    fixed = dataclasses.replace(
        config, supports=dataclasses.replace(config.supports, kind=SupportKind.FIXED)
    )
    on_axis, axis_labels = wing_sensor_geometry(fixed, chord_fractions=(0.0,))
    edges, edge_labels = wing_sensor_geometry(fixed)
    model = build_aircraft(fixed)
    # A clamped fuselage: its points do not move, and no FE DOF is observed for them.
    C = observation_matrix(model, on_axis, axis_labels)
    assert not C[:4].any()
    axis_modes = fe_modes(fixed, on_axis, axis_labels, n_modes=10)
    edge_modes = fe_modes(fixed, edges, edge_labels, n_modes=10)
    seen_on_axis = np.linalg.norm(axis_modes.mode_shapes, axis=0)
    seen_at_edges = np.linalg.norm(edge_modes.mode_shapes, axis=0)
    # Torsion (and in-plane) modes: invisible on the axis, visible at the edges.
    invisible = seen_on_axis < 1e-12 * seen_on_axis.max()
    assert invisible.sum() >= 2
    assert np.all(seen_at_edges[invisible] > 1e-3 * seen_at_edges.max())


def test_sensor_layout_numbering() -> None:
    config = small()
    geometry, labels = wing_sensor_geometry(config, span_fractions=(0.5, 1.0))
    assert geometry.node_ids.tolist() == [
        1,
        2,
        3,
        4,
        1011,
        1012,
        1021,
        1022,
        2011,
        2012,
        2021,
        2022,
    ]
    assert labels[4] == "1011+z"
    y_tip = config.fuselage.width / 2 + config.wing.semi_span
    np.testing.assert_allclose(geometry.position(2022), [config.wing.chord / 2, -y_tip, 0.0])
    np.testing.assert_allclose(
        geometry.position(1011), [-config.wing.chord / 2, 0.323 / 2 + 1.651 / 2, 0.0]
    )


def test_bad_geometry_is_refused() -> None:
    config = small()
    far = SensorGeometry(np.array([5]), np.array([[0.0, 3.0, 0.0]]))
    with pytest.raises(
        ValidationError, match=r"test node 5 at \(0, 3, 0\) m is .* from the nearest"
    ):
        fe_modes(config, far, ("5+z",))
    with pytest.raises(ValidationError, match="node 6 is not in the test geometry"):
        fe_modes(config, far, ("6+z",))
    with pytest.raises(ValidationError, match="node_ids: expected distinct"):
        SensorGeometry(np.array([1, 1]), np.zeros((2, 3)))
    with pytest.raises(
        ValidationError, match=r"coordinates_m: expected finite values of shape \(1, 3\)"
    ):
        SensorGeometry(np.array([1]), np.zeros((1, 2)))
    with pytest.raises(ValidationError, match="chord_fractions"):
        wing_sensor_geometry(config, chord_fractions=(0.7,))
