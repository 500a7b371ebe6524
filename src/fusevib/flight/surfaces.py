"""Where the air acts on the flying aircraft: wing strips (the roots' included), tails, fuselage.

Every aerodynamic load acts at a point ``P`` whose six small motions (three translations in m,
three rotations in rad, FE axes) are a linear reading ``T_P q`` of the FE displacement vector
``q``: a wing node reads its own DOFs; a point rigidly attached to the fuselage at ``r`` (m
from the fuselage node) reads ``u_P = u_F + theta_F x r``, ``theta_P = theta_F``
(:func:`rigid_reading`). A 6-vector load ``f_P`` (N, N m) at ``P`` is the nodal load
``T_P^T f_P``: the same matrix, transposed, so the loads do the work the motions say.

The wing's strips are :func:`fusevib.aero.strip.wing_strips`'s, one at each beam node, plus
the one that :mod:`fusevib.aero.strip` leaves out: the root's half element. On a clamped wing
it does not move; on a flying aircraft it follows the fuselage (heave, roll times its span
station, pitch) and carries ``1 / (2 n_elements)`` of each wing's lift, so it is kept here,
read through the rigid link of the root point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fusevib.aero.strip import wing_strips
from fusevib.core.fuselage import FUSELAGE_FE_LABELS
from fusevib.core.validation import FloatArray
from fusevib.structure.aircraft import LiftingSurface
from fusevib.structure.fe.aircraft_model import DOF_NAMES, AircraftModel


def _skew(r: FloatArray) -> FloatArray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def rigid_reading(model: AircraftModel, position_m: FloatArray) -> FloatArray:
    """Return the reading ``T_P`` (6 x n_dof) of a point rigidly attached to the fuselage at ``position_m``.

    Parameters
    ----------
    model : AircraftModel
        A model that keeps the fuselage DOFs (any support but fixed).
    position_m : array_like, shape (3,)
        ``r`` (m, FE axes, from the fuselage node).

    Returns
    -------
    ndarray, shape (6, n_dof)
    """
    labels = model.structural.dof_labels
    columns = [labels.index(label) for label in FUSELAGE_FE_LABELS]
    link = np.eye(6)
    link[:3, 3:] = -_skew(np.asarray(position_m, dtype=float))  # u = u_F + theta x r
    reading = np.zeros((6, len(labels)))
    reading[:, columns] = link
    return reading


def node_reading(model: AircraftModel, node: str) -> FloatArray:
    """Return the reading ``T_P`` (6 x n_dof) of a wing node's own six DOFs."""
    labels = model.structural.dof_labels
    reading = np.zeros((6, len(labels)))
    for d, dof in enumerate(DOF_NAMES):
        reading[d, labels.index(f"{node}.{dof}")] = 1.0
    return reading


@dataclass(frozen=True, eq=False)
class FlightStrips:
    """The wing strips of a flying aircraft: right wing root to tip, then left.

    Attributes
    ----------
    names : tuple of str
        ``R0`` (the right root, moving with the fuselage), ``R1 .. R<n>``, then ``L0 .. L<n>``.
    span_positions_m : ndarray, shape (n_strips,)
        FE ``y`` of each strip's node (m).
    widths_m : ndarray, shape (n_strips,)
        Strip widths ``dy`` (m): half an element at the root and at the tip.
    readings : ndarray, shape (n_strips, 6, n_dof)
        ``T_P`` of each strip's node (on the elastic axis).
    chord_m, elastic_axis, lift_curve_slope : float
        As in :class:`fusevib.aero.strip.WingStrips` (m, fraction of chord, 1/rad).
    """

    names: tuple[str, ...]
    span_positions_m: FloatArray
    widths_m: FloatArray
    readings: FloatArray
    chord_m: float
    elastic_axis: float
    lift_curve_slope: float

    @property
    def semichord_m(self) -> float:
        """``b = c / 2`` (m)."""
        return 0.5 * self.chord_m

    @property
    def theodorsen_a(self) -> float:
        """Theodorsen's ``a`` (-): the elastic axis ``a b`` aft of mid-chord."""
        return 2.0 * self.elastic_axis - 1.0

    @property
    def ac_ahead_m(self) -> float:
        """``d = b (a + 1/2)`` (m): the quarter chord ahead of the elastic axis (FE ``x``)."""
        return self.semichord_m * (self.theodorsen_a + 0.5)

    @property
    def areas_m2(self) -> FloatArray:
        """Strip areas ``c dy`` (m^2)."""
        return np.asarray(self.chord_m * self.widths_m)

    @property
    def area_m2(self) -> float:
        """Total strip area (m^2): both wings' planform, root to tip."""
        return float(np.sum(self.areas_m2))


def flight_strips(model: AircraftModel, *, lift_curve_slope: float = 2.0 * math.pi) -> FlightStrips:
    """Return the strips of :func:`fusevib.aero.strip.wing_strips` plus the two roots' half elements.

    Parameters
    ----------
    model : AircraftModel
        A beam-wing aircraft that keeps its fuselage DOFs.
    lift_curve_slope : float, default 2 pi
        Section lift slope ``a_l`` (1/rad).

    Returns
    -------
    FlightStrips
    """
    base = wing_strips(model, lift_curve_slope=lift_curve_slope)
    stations = np.asarray(model.wing_stations_m, dtype=float)
    root_width = 0.5 * (stations[1] - stations[0])
    half = 0.5 * model.config.fuselage.width
    n = len(model.span_lines["R"])
    names: list[str] = []
    positions: list[float] = []
    widths: list[float] = []
    readings: list[FloatArray] = []
    for s, side in enumerate(("R", "L")):
        sign = 1.0 if side == "R" else -1.0
        names.append(f"{side}0")
        positions.append(sign * half)
        widths.append(root_width)
        readings.append(rigid_reading(model, np.array([0.0, sign * half, 0.0])))
        for k in range(n):
            node = base.nodes[s * n + k]
            names.append(node)
            positions.append(float(base.span_positions_m[s * n + k]))
            widths.append(float(base.widths_m[s * n + k]))
            readings.append(node_reading(model, node))
    return FlightStrips(
        names=tuple(names),
        span_positions_m=np.asarray(positions),
        widths_m=np.asarray(widths),
        readings=np.asarray(readings),
        chord_m=base.chord_m,
        elastic_axis=base.elastic_axis,
        lift_curve_slope=base.lift_curve_slope,
    )


@dataclass(frozen=True, eq=False)
class TailSurface:
    """A rigid tail surface on the fuselage, quasi-steady.

    Attributes
    ----------
    name : str
        ``"horizontal_tail"`` or ``"vertical_tail"``.
    surface : LiftingSurface
        Its area, span, aerodynamic centre and lift slope.
    normal : ndarray, shape (3,)
        Its normal at trim, the direction of its lift (FE ``z`` for a horizontal tail, ``y``
        for a fin).
    reading : ndarray, shape (6, n_dof)
        ``T_P`` of its aerodynamic centre.
    """

    name: str
    surface: LiftingSurface
    normal: FloatArray
    reading: FloatArray

    @property
    def position_m(self) -> FloatArray:
        """Aerodynamic centre (m, FE axes)."""
        return np.asarray(self.surface.position_m, dtype=float)


#: Each tail's lift direction at trim (FE axes): up for the horizontal tail, sideways for the fin.
TAIL_NORMALS = {"horizontal_tail": (0.0, 0.0, 1.0), "vertical_tail": (0.0, 1.0, 0.0)}


def tail_surfaces(model: AircraftModel) -> tuple[TailSurface, ...]:
    """Return the horizontal tail and the fin of ``model.config`` that are there, in that order."""
    config = model.config
    tails = []
    for name in config.tail_names:
        surface = getattr(config, name)
        position = np.asarray(surface.position_m, dtype=float)
        tails.append(
            TailSurface(
                name=name,
                surface=surface,
                normal=np.asarray(TAIL_NORMALS[name]),
                reading=rigid_reading(model, position),
            )
        )
    return tuple(tails)
