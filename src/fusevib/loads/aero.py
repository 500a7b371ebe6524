"""Gust velocities to wing nodal forces by quasi-steady strip theory.

Each wing node carries a strip of chord ``c_i`` and width ``dy_i`` (its tributary width:
half the distance to each neighbour, and the whole half-distance at the ends). A vertical gust
``w_up`` changes the strip's angle of attack by ``w_up / V``, so its lift changes by

    dL_i = 1/2 rho V^2 c_i dy_i a (w_up,i / V) = 1/2 rho V a c_i dy_i w_up,i     (N, positive up)

with ``rho`` the air density, ``V`` the airspeed and ``a`` the lift-curve slope (1/rad,
2 pi for a thin aerofoil). Quasi-steady: no lift lag (Kussner/Wagner) and no spanwise
induced-velocity (downwash) correction; both reduce the gust loads at reduced frequencies
``omega c / (2 V)`` above about 0.05.

What this leaves out matters more than those: the strip's own motion. A wing moving up at
``dz/dt`` meets the air at ``-dz/dt / V`` less incidence, which is a lift against the motion,
an aerodynamic damping. Here the lift comes from the gust alone, so a structure driven by
these loads has only its structural damping; its resonant response is overstated, and the
loads are not upper bounds of the response they cause. The strips also start at the first
wing node: the strip between the root and that node, ``1 / n_elements`` of the span, carries
no lift.

The spanwise variation of a vertical turbulence field follows MIL-F-8785C's rotational gust:
``p_g = dw_g / dy``, so the (downward, body-axis) gust at span station ``y`` (m, positive
right) is ``w(y) = w_g + p_g y``: uniform heave plus the antisymmetric part that rolls the
aircraft, correlated across the span by construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import ArrayInput, FloatArray, as_scalar, as_signal_array, as_vector

#: ISA sea-level air density (kg/m^3).
SEA_LEVEL_DENSITY = 1.225
#: The turbulence components that make the spanwise vertical gust ``w + p y``: two shapes.
SPANWISE_GUST_CHANNELS = ("w", "p")


@dataclass(frozen=True)
class Strips:
    """Aerodynamic strips at the wing nodes.

    Attributes
    ----------
    span_positions_m : ndarray, shape (n,)
        Span station of each node (m), strictly increasing, positive to the right.
    chords_m : ndarray, shape (n,)
        Chord at each node (m).
    widths_m : ndarray, shape (n,)
        Tributary width of each strip (m).
    """

    span_positions_m: FloatArray
    chords_m: FloatArray
    widths_m: FloatArray

    @property
    def area_m2(self) -> float:
        """Sum of the strip areas (m^2)."""
        return float(np.sum(self.chords_m * self.widths_m))


def strips_at_nodes(span_positions_m: ArrayInput, chord_m: float | ArrayInput) -> Strips:
    """Build strips around wing nodes, with tributary widths.

    Parameters
    ----------
    span_positions_m : array_like, shape (n,)
        Node span stations (m), strictly increasing (at least two).
    chord_m : float or array_like, shape (n,)
        Chord (m), one value or one per node.
    """
    y = np.array(as_vector(span_positions_m, "span_positions"), dtype=float)
    if y.size < 2 or np.any(np.diff(y) <= 0.0):
        raise ValidationError(
            "span_positions: expected at least two strictly increasing stations (m)"
        )
    if np.ndim(chord_m) == 0:
        chords = np.full(y.size, as_scalar(chord_m, "chord", positive=True, unit="m"))
    else:
        chords = np.array(as_vector(chord_m, "chord", length=y.size), dtype=float)
        if np.any(chords <= 0.0):
            raise ValidationError("chord: expected positive chords (m)")
    edges = np.concatenate([[y[0]], 0.5 * (y[1:] + y[:-1]), [y[-1]]])
    return Strips(span_positions_m=y, chords_m=chords, widths_m=np.diff(edges))


def spanwise_vertical_gust(turbulence: TimeSignals, span_positions_m: ArrayInput) -> FloatArray:
    """Downward gust ``w + p y`` (m/s) at each span station, from turbulence with ``w``, ``p``.

    Parameters
    ----------
    turbulence : TimeSignals
        With channels ``w`` (m/s, positive down) and ``p`` (rad/s), among others.
    span_positions_m : array_like, shape (n_stations,)
        Span stations ``y`` (m, positive to the right).

    Returns
    -------
    ndarray, shape (n_samples, n_stations)
    """
    y = np.array(as_vector(span_positions_m, "span_positions"), dtype=float)
    w, p = (turbulence.channel(name) for name in SPANWISE_GUST_CHANNELS)
    field: FloatArray = w[:, None] + p[:, None] * y[None, :]
    return field


def strip_lift(
    gust_down_m_s: ArrayInput,
    strips: Strips,
    *,
    airspeed_m_s: float,
    air_density: float = SEA_LEVEL_DENSITY,
    lift_curve_slope: float = 2.0 * math.pi,
) -> FloatArray:
    """Quasi-steady lift increments (N, positive up) at each strip.

    Parameters
    ----------
    gust_down_m_s : array_like, shape (n_samples, n_strips)
        Vertical gust velocity at each strip (m/s), body axes, positive down.
    strips : Strips
        Chords and widths (:func:`strips_at_nodes`).
    airspeed_m_s : float
        True airspeed (m/s).
    air_density : float, default 1.225
        kg/m^3.
    lift_curve_slope : float, default 2 pi
        Strip lift-curve slope (1/rad).

    Returns
    -------
    ndarray, shape (n_samples, n_strips)
    """
    w = as_signal_array(gust_down_m_s, "gust_down_m_s", n_channels=strips.span_positions_m.size)
    V = as_scalar(airspeed_m_s, "airspeed", positive=True, unit="m/s")
    rho = as_scalar(air_density, "air_density", positive=True, unit="kg/m^3")
    a = as_scalar(lift_curve_slope, "lift_curve_slope", positive=True, unit="1/rad")
    per_velocity = 0.5 * rho * V * a * strips.chords_m * strips.widths_m  # N per (m/s)
    lift: FloatArray = -w * per_velocity[None, :]  # an up-gust (w < 0) lifts
    return lift
