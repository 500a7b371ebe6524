"""The FE aircraft's modes at a test's measured DOFs, to compare with a ground vibration test.

**Axes.** A test's node coordinates are taken in the FE model's axes
(:mod:`fusevib.structure.fe.aircraft_model`): origin at the fuselage centre, x forward,
y towards the right wing tip, z up, in metres. UFF direction codes 1-6 are +x, +y, +z,
+rx, +ry, +rz in these axes (negative codes the opposite sense).

**Which FE node a test node means.** Test node numbers are the test's own; a node is placed on
the FE model by its coordinates, never by its number:

- a point inside the fuselage box (``|x| <= length/2``, ``|y| <= width/2``,
  ``|z| <= height/2``) moves with the rigid fuselage node ``F`` (zero motion when the fuselage
  is fixed);
- any other point moves with the nearest wing node of its side (``R<k>`` for ``y > 0``,
  ``L<k>`` for ``y < 0``; on a plate wing the nearest plate node), which must be within one
  chord and one element length of it.

In both cases the point follows its FE node as a rigid body, ``u = u_n + theta_n x r``,
``theta = theta_n``, with ``r`` the point's offset from the node: a vertical sensor at the
leading edge of a beam wing (``r = (c/2, 0, 0)``) reads ``u_z - (c/2) theta_y`` and so sees
torsion, one on the elastic axis does not.

:func:`wing_sensor_geometry` writes such a layout with a fixed numbering (see there),
:func:`fe_modes` gives the FE model's modes at its DOFs as a :class:`~fusevib.gvt.ModeSet`,
and :func:`simulate_gvt` the modes a test of the model would find, with seeded noise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fusevib.analysis.modal import modal_analysis
from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import ArrayInput, FloatArray, readonly
from fusevib.gvt.modeset import ModeSet, dof_label, parse_dof_label
from fusevib.structure.aircraft import AircraftConfig
from fusevib.structure.fe.aircraft_model import DOF_NAMES, AircraftModel, build_aircraft

IntArray = NDArray[np.int64]

#: Slack (m) on the fuselage box and on the distance to the nearest wing node.
_TOLERANCE_M = 1e-9


@dataclass(frozen=True, eq=False)
class SensorGeometry:
    """Test node numbers and their coordinates (m, FE axes: x forward, y right, z up).

    Attributes
    ----------
    node_ids : ndarray of int, shape (n_nodes,)
        Distinct non-negative node numbers (as in a UFF 2411/15 block).
    coordinates_m : ndarray, shape (n_nodes, 3)
        Node positions (m) from the fuselage centre.
    """

    node_ids: IntArray
    coordinates_m: FloatArray

    def __post_init__(self) -> None:
        """Check shapes, finiteness and distinct node numbers; store read-only arrays."""
        ids = np.asarray(self.node_ids)
        if ids.ndim != 1 or ids.shape[0] == 0 or not np.issubdtype(ids.dtype, np.integer):
            raise ValidationError(
                f"node_ids: expected a non-empty 1-D array of integers, got {ids.dtype} "
                f"of shape {ids.shape}"
            )
        if np.any(ids < 0) or np.unique(ids).shape[0] != ids.shape[0]:
            raise ValidationError("node_ids: expected distinct non-negative node numbers")
        xyz = np.asarray(self.coordinates_m, dtype=float)
        if xyz.shape != (ids.shape[0], 3) or not np.all(np.isfinite(xyz)):
            raise ValidationError(
                f"coordinates_m: expected finite values of shape ({ids.shape[0]}, 3), "
                f"got shape {xyz.shape}"
            )
        object.__setattr__(self, "node_ids", readonly(ids.astype(np.int64)))
        object.__setattr__(self, "coordinates_m", readonly(xyz))

    def position(self, node: int) -> FloatArray:
        """Coordinates (m) of test node ``node``, shape (3,)."""
        where = np.flatnonzero(self.node_ids == node)
        if where.shape[0] == 0:
            raise ValidationError(
                f"dof_labels: node {node} is not in the test geometry "
                f"(nodes {', '.join(str(n) for n in self.node_ids[:8])}"
                f"{', ...' if self.node_ids.shape[0] > 8 else ''})"
            )
        result: FloatArray = self.coordinates_m[int(where[0])]
        return result


def wing_sensor_geometry(
    config: AircraftConfig,
    *,
    span_fractions: Sequence[float] = (0.25, 0.5, 0.75, 1.0),
    chord_fractions: Sequence[float] = (-0.5, 0.5),
    fuselage_points: bool = True,
) -> tuple[SensorGeometry, tuple[str, ...]]:
    """Lay out vertical (+z) sensors on both wings and the fuselage top face.

    Numbering: fuselage top-face points ``1..4`` at ``(+-L/4, +-w/4, h/2)``; right wing node
    ``1000 + 10 k + j`` and left wing node ``2000 + 10 k + j`` for span station ``k``
    (1-based, in ``span_fractions`` order) and chord row ``j`` (1-based, in ``chord_fractions``
    order).

    Parameters
    ----------
    config : AircraftConfig
        The aircraft (its fuselage size, wing semi-span and chord).
    span_fractions : sequence of float, default (0.25, 0.5, 0.75, 1.0)
        Stations as fractions of the semi-span from the root, each in (0, 1], at most 99.
    chord_fractions : sequence of float, default (-0.5, 0.5)
        Chordwise positions as fractions of the chord forward of the elastic axis (the
        mid-chord): ``0.5`` is the leading edge, ``-0.5`` the trailing edge; at most 9.
    fuselage_points : bool, default True
        Add the four fuselage points.

    Returns
    -------
    geometry : SensorGeometry
        The nodes.
    dof_labels : tuple of str
        One ``"<node>+z"`` per node, in node order.
    """
    spans = [float(s) for s in span_fractions]
    chords = [float(c) for c in chord_fractions]
    if not spans or len(spans) > 99 or any(not 0.0 < s <= 1.0 for s in spans):
        raise ValidationError(
            f"span_fractions: expected 1 to 99 fractions in (0, 1], got {span_fractions!r}"
        )
    if not chords or len(chords) > 9 or any(abs(c) > 0.5 for c in chords):
        raise ValidationError(
            f"chord_fractions: expected 1 to 9 fractions in [-0.5, 0.5], got {chord_fractions!r}"
        )
    fus, wing = config.fuselage, config.wing
    ids: list[int] = []
    xyz: list[tuple[float, float, float]] = []
    if fuselage_points:
        for n, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1)), start=1):
            ids.append(n)
            xyz.append((sx * fus.length / 4, sy * fus.width / 4, fus.height / 2))
    for base, sign in ((1000, 1.0), (2000, -1.0)):
        for k, s in enumerate(spans, start=1):
            for j, c in enumerate(chords, start=1):
                ids.append(base + 10 * k + j)
                xyz.append((c * wing.chord, sign * (fus.width / 2 + s * wing.semi_span), 0.0))
    geometry = SensorGeometry(np.array(ids, dtype=np.int64), np.array(xyz))
    return geometry, tuple(dof_label(int(n), 3) for n in ids)


def _link_row(offset: FloatArray, code: int) -> FloatArray:
    """Row of ``u_point = L u_node`` for one UFF direction code (6 node DOFs, rigid offset)."""
    axis = abs(code) - 1
    row = np.zeros(6)
    row[axis] = 1.0
    if axis < 3:
        rx, ry, rz = offset
        # (theta x r)_axis as a row over (theta_x, theta_y, theta_z)
        row[3:] = [(0.0, rz, -ry), (-rz, 0.0, rx), (ry, -rx, 0.0)][axis]
    signed: FloatArray = row * (1.0 if code > 0 else -1.0)
    return signed


def _fe_node(model: AircraftModel, point: FloatArray, node: int) -> tuple[str, FloatArray]:
    """Find the FE node a test point follows, and the point's offset from it (m)."""
    fus = model.config.fuselage
    half = np.array([fus.length, fus.width, fus.height]) / 2 + _TOLERANCE_M
    if np.all(np.abs(point) <= half):
        return "F", point.copy()
    side = "R" if point[1] > 0.0 else "L"
    names = [n for n in model.node_positions if n.startswith(side)]
    positions = np.array([model.node_positions[n] for n in names])
    distances = np.linalg.norm(positions - point, axis=1)
    best = int(np.argmin(distances))
    element = model.config.wing.semi_span / model.config.wing.n_elements
    reach = float(np.hypot(model.config.wing.chord, element))
    if distances[best] > reach + _TOLERANCE_M:
        raise ValidationError(
            f"geometry: test node {node} at ({point[0]:.4g}, {point[1]:.4g}, {point[2]:.4g}) m "
            f"is {distances[best]:.4g} m from the nearest FE node {names[best]}; expected a "
            "point on the fuselage or a wing (FE axes: x forward, y right, z up, from the "
            "fuselage centre)"
        )
    return names[best], point - positions[best]


def observation_matrix(
    model: AircraftModel, geometry: SensorGeometry, dof_labels: Sequence[str]
) -> FloatArray:
    """Map the FE DOFs to the test's measured DOFs (see the module docstring).

    Parameters
    ----------
    model : AircraftModel
        The assembled aircraft.
    geometry : SensorGeometry
        The test nodes.
    dof_labels : sequence of str
        Measured DOFs, as ``dof_label(node, direction)``.

    Returns
    -------
    ndarray, shape (len(dof_labels), n_fe_dof)
        ``y = C q``: the measured displacement (m) or rotation (rad) from the FE DOFs.
    """
    labels = model.structural.dof_labels
    index = {label: i for i, label in enumerate(labels)}
    C = np.zeros((len(dof_labels), len(labels)))
    for row, label in enumerate(dof_labels):
        node, code = parse_dof_label(label)
        name, offset = _fe_node(model, geometry.position(node), node)
        link = _link_row(offset, code)
        for d, weight in enumerate(link):
            column = index.get(f"{name}.{DOF_NAMES[d]}")
            if column is not None and weight != 0.0:  # a fixed fuselage has no DOFs
                C[row, column] = weight
    return C


def model_modes(
    model: AircraftModel,
    geometry: SensorGeometry,
    dof_labels: Sequence[str],
    *,
    n_modes: int = 20,
) -> ModeSet:
    """Compute an assembled aircraft's lowest modes at the measured DOFs (see :func:`fe_modes`)."""
    labels = tuple(str(label) for label in dof_labels)
    if not labels:
        raise ValidationError("dof_labels: expected at least one measured DOF")
    C = observation_matrix(model, geometry, labels)
    n = min(int(n_modes), model.structural.n_dof)
    modal = modal_analysis(model.structural, n_modes=n)
    return ModeSet(
        natural_frequencies_hz=modal.natural_frequencies_hz,
        damping_ratios=model.config.damping_ratios(modal.natural_frequencies_rad_s),
        mode_shapes=(C @ modal.mode_shapes).astype(complex),
        dof_labels=labels,
    )


def fe_modes(
    config: AircraftConfig,
    geometry: SensorGeometry,
    dof_labels: Sequence[str],
    *,
    n_modes: int = 20,
) -> ModeSet:
    """Compute the FE aircraft's lowest modes at a test's measured DOFs.

    Parameters
    ----------
    config : AircraftConfig
        The aircraft (e.g. from :func:`fusevib.io.aircraft_file.read_aircraft`).
    geometry : SensorGeometry
        Test node numbers and coordinates (m, FE axes: x forward, y right, z up).
    dof_labels : sequence of str
        The measured DOFs, ``dof_label(node, direction)``, the rows of the result.
    n_modes : int, default 20
        Number of lowest modes (rigid-body ones included; at most the model's DOFs).

    Returns
    -------
    ModeSet
        Natural frequencies (Hz), the model's damping ratios, and the unit-modal-mass mode
        shapes (m or rad per sqrt(kg m^2)) read at ``dof_labels``. A mode that does not move
        the measured DOFs (a torsion mode seen only on the elastic axis) has a zero column.
    """
    if isinstance(n_modes, bool) or not isinstance(n_modes, int) or n_modes < 1:
        raise ValidationError(f"n_modes: expected a positive integer, got {n_modes!r}")
    return model_modes(build_aircraft(config), geometry, dof_labels, n_modes=n_modes)


def geometry_from_arrays(node_ids: ArrayInput, coordinates_m: ArrayInput) -> SensorGeometry:
    """Build a :class:`SensorGeometry` from a UFF reader's node numbers and coordinates (m)."""
    return SensorGeometry(np.asarray(node_ids, dtype=np.int64), np.asarray(coordinates_m))


def simulate_gvt(
    config: AircraftConfig,
    geometry: SensorGeometry,
    dof_labels: Sequence[str],
    *,
    noise: float = 0.01,
    seed: int = 0,
    n_modes: int = 16,
    min_frequency_hz: float = 0.5,
) -> ModeSet:
    """Simulate the modes a ground vibration test of ``config`` finds: FE modes with noise.

    Of the lowest ``n_modes`` FE modes, those above ``min_frequency_hz`` (no rigid-body modes)
    that move the sensors (shape norm at ``dof_labels`` above 1e-6 of the largest; a torsion
    mode seen only on the elastic axis does not) are kept. Each natural frequency is
    multiplied by ``1 + noise n`` and each shape component gets ``noise max|phi_r| n`` added,
    ``n`` independent standard normal numbers (``numpy.random.default_rng(seed)``): ``noise``
    is one standard deviation, relative. Shapes stay real; damping is the model's.

    Parameters
    ----------
    config : AircraftConfig
        The aircraft tested.
    geometry : SensorGeometry
        The test nodes.
    dof_labels : sequence of str
        The measured DOFs.
    noise : float, default 0.01
        Relative noise (one standard deviation) on frequencies and shapes.
    seed : int, default 0
        Seed of the noise.
    n_modes : int, default 16
        FE modes computed (rigid-body ones included).
    min_frequency_hz : float, default 0.5
        Modes below it are left out (Hz).

    Returns
    -------
    ModeSet
        The 'measured' modes, ascending frequency, shapes at ``dof_labels``.
    """
    if isinstance(noise, bool) or not isinstance(noise, int | float) or not noise >= 0.0:
        raise ValidationError(f"noise: expected a non-negative number, got {noise!r}")
    modes = fe_modes(config, geometry, dof_labels, n_modes=n_modes)
    norm = np.linalg.norm(modes.mode_shapes, axis=0)
    seen = (modes.natural_frequencies_hz > min_frequency_hz) & (norm > 1e-6 * norm.max())
    if not seen.any():
        raise ValidationError(
            f"dof_labels: none of the lowest {n_modes} modes above {min_frequency_hz:g} Hz moves "
            "the sensors"
        )
    rng = np.random.default_rng(seed)
    freq = modes.natural_frequencies_hz[seen] * (1.0 + noise * rng.standard_normal(seen.sum()))
    shapes = modes.mode_shapes[:, seen].real
    shapes = shapes + noise * np.abs(shapes).max(axis=0) * rng.standard_normal(shapes.shape)
    order = np.argsort(freq)
    return ModeSet(
        freq[order], modes.damping_ratios[seen][order], shapes[:, order], modes.dof_labels
    )
