"""Wing deflection, slope, curvature and surface strain at any span station of the beam wings.

Deflection and slope: within each beam element the flapwise deflection is the cubic Hermite
interpolant of the two nodes' deflections ``w`` (``uz``, m) and rotations (rad). This is exact
for Euler-Bernoulli elements. The model's elements are Timoshenko beams, whose nodal rotation
``psi`` is the bending slope without the shear angle ``gamma = V / (kappa G A)``: nodal values
are exact, and between nodes the interpolant is off by a fraction of the shear deflection
(slope by at most ``1.5 gamma``; under 1e-4 of the largest value for the default wing).

Curvature: the bending curvature is ``psi'``. Its exact average over element ``e`` is
``(psi[e+1] - psi[e]) / L_e``, assigned to the element's midpoint and interpolated linearly
between midpoints (extrapolated over the outer half-elements). This is exact for any moment
linear over each pair of elements (point loads at nodes) and converges at second order
otherwise; it does not differentiate the cubic, whose second derivative would carry an error
``6 gamma / L_e`` that grows as the mesh is refined.

The slope along the span ``s`` (from root to tip) is ``+rx`` on the right wing (span along +y)
and ``-rx`` on the left wing (span along -y). The root node follows the fuselage:
``w = uz_F + rx_F y_root - ry_F x_root``. On a plate wing the fields are read along its
mid-chord node line (the elastic axis of a uniform plate).

The surface strain along the span at height ``c`` above the wing's neutral plane is
``epsilon = -c psi'`` (the upper skin shortens when the wing bends up).

Every quantity is linear in the DOF vector, so each is returned as a matrix ``W`` of shape
(n_stations, n_dof): ``values = displacements @ W.T`` for a response history of shape
(n_samples, n_dof), or ``W @ X`` for the stations' modal shapes (outputs of a modal model).
"""

from __future__ import annotations

import enum

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.fuselage import FUSELAGE_FE_LABELS, FuselageDOF
from fusevib.core.validation import ArrayInput, FloatArray, as_vector
from fusevib.structure.aircraft import WingStructure
from fusevib.structure.fe.aircraft_model import AircraftModel, _rigid_link


class WingSide(enum.Enum):
    """Which wing."""

    RIGHT = "R"
    LEFT = "L"


class WingQuantity(enum.Enum):
    """What is read at the stations."""

    DEFLECTION = "deflection"  # w (m), upwards
    SLOPE = "slope"  # w' (rad) along the span from root to tip
    CURVATURE = "curvature"  # w'' (1/m)


def _hermite(xi: FloatArray, length: FloatArray, derivative: int) -> FloatArray:
    """Hermite basis (w1, w1', w2, w2') at ``xi`` in [0, 1], differentiated ``derivative`` times in s."""
    if derivative == 0:
        basis = [
            1 - 3 * xi**2 + 2 * xi**3,
            length * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3,
            length * (-(xi**2) + xi**3),
        ]
    else:
        basis = [
            (-6 * xi + 6 * xi**2) / length,
            1 - 4 * xi + 3 * xi**2,
            (6 * xi - 6 * xi**2) / length,
            -2 * xi + 3 * xi**2,
        ]
    return np.stack(basis, axis=-1)


def _curvature_rows(nodes: FloatArray, slope: FloatArray, stations: FloatArray) -> FloatArray:
    """Element-average curvatures at the midpoints, interpolated linearly to the stations."""
    lengths = np.diff(nodes)
    average = (slope[1:] - slope[:-1]) / lengths[:, None]  # (n_elements, n_dof)
    if average.shape[0] == 1:
        return np.repeat(average, stations.size, axis=0)
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    left = np.clip(np.searchsorted(mid, stations, side="right") - 1, 0, mid.size - 2)
    weight = ((stations - mid[left]) / (mid[left + 1] - mid[left]))[:, None]
    rows: FloatArray = (1.0 - weight) * average[left] + weight * average[left + 1]
    return rows


def _line(model: AircraftModel, side: WingSide, chord_index: int | None) -> tuple[str, ...]:
    """Return the span-line node names: the elastic axis, or chord station ``chord_index`` of a plate."""
    if chord_index is None:
        return model.span_lines[side.value]
    wing = model.config.wing
    if wing.structure is not WingStructure.PLATE:
        raise ValidationError("chord_index: only a plate wing has chord stations")
    if not 0 <= chord_index <= wing.chordwise_elements:
        raise ValidationError(
            f"chord_index: expected 0 to {wing.chordwise_elements} (leading to trailing edge), "
            f"got {chord_index}"
        )
    return tuple(f"{side.value}{k}c{chord_index}" for k in range(1, wing.n_elements + 1))


def _node_rows(
    model: AircraftModel, side: WingSide, chord_index: int | None = None
) -> tuple[FloatArray, FloatArray]:
    """Rows mapping the DOF vector to each span-line node's deflection and span slope: (n_nodes, n_dof)."""
    labels = model.structural.dof_labels
    index = {label: i for i, label in enumerate(labels)}
    line = _line(model, side, chord_index)
    sign = 1.0 if side is WingSide.RIGHT else -1.0
    w = np.zeros((len(line) + 1, len(labels)))
    slope = np.zeros((len(line) + 1, len(labels)))
    if FuselageDOF.Z.fe_label in index:  # the root follows the fuselage (absent when it is clamped)
        first = model.node_positions[line[0]]
        root = np.array([first[0], sign * 0.5 * model.config.fuselage.width, first[2]])
        link = _rigid_link(root)
        fuselage = [index[d] for d in FUSELAGE_FE_LABELS]
        w[0, fuselage] = link[2]
        slope[0, fuselage] = sign * link[3]
    for k, node in enumerate(line, start=1):
        w[k, index[f"{node}.uz"]] = 1.0
        slope[k, index[f"{node}.rx"]] = sign
    return w, slope


def wing_field(
    model: AircraftModel,
    side: WingSide,
    stations_m: ArrayInput,
    quantity: WingQuantity = WingQuantity.DEFLECTION,
    *,
    chord_index: int | None = None,
) -> FloatArray:
    """Matrix reading ``quantity`` at span stations of one wing from the DOF vector.

    Parameters
    ----------
    model : AircraftModel
        The assembled aircraft.
    side : WingSide
        Right or left wing.
    stations_m : array_like, shape (n_stations,)
        Distances from the wing root (m), each in ``[0, semi_span]``.
    quantity : WingQuantity
        Deflection (m), slope (rad) or curvature (1/m).
    chord_index : int, optional
        Plate wings: read along chord station ``chord_index`` (0 = leading edge) instead of
        the mid-chord line.

    Returns
    -------
    ndarray, shape (n_stations, n_dof)
    """
    stations = as_vector(stations_m, "stations_m")
    nodes = model.wing_stations_m
    span = float(nodes[-1])
    if np.any(stations < 0.0) or np.any(stations > span * (1 + 1e-12)):
        raise ValidationError(
            f"stations_m: expected distances from the root in [0, {span}] m, "
            f"got {stations.min():.6g} .. {stations.max():.6g} m"
        )
    w, slope = _node_rows(model, side, chord_index)
    if quantity is WingQuantity.CURVATURE:
        return _curvature_rows(nodes, slope, stations)
    element = np.clip(np.searchsorted(nodes, stations, side="right") - 1, 0, nodes.size - 2)
    length = nodes[element + 1] - nodes[element]
    xi = (stations - nodes[element]) / length
    basis = _hermite(xi, length, 0 if quantity is WingQuantity.DEFLECTION else 1)
    rows: FloatArray = (
        basis[:, 0:1] * w[element]
        + basis[:, 1:2] * slope[element]
        + basis[:, 2:3] * w[element + 1]
        + basis[:, 3:4] * slope[element + 1]
    )
    return rows


def surface_strain(
    model: AircraftModel, side: WingSide, stations_m: ArrayInput, height_m: float
) -> FloatArray:
    """Matrix reading the spanwise surface strain ``-height psi'`` (m/m) at the stations.

    ``height_m`` is the distance of the surface above the neutral plane (m): positive for the
    upper skin, negative for the lower one.
    """
    return -float(height_m) * wing_field(model, side, stations_m, WingQuantity.CURVATURE)
