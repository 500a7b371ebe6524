"""The flight modes of the flying aircraft: short period, phugoid, roll, Dutch roll, spiral.

The three positions of the aircraft (its rigid-body translations) feed back into nothing, so
their roots are exactly zero and they are left out; so is the heading root (zero: a turned
flight path at unchanged sideslip). The remaining rigid-body roots are named on the
quasi-steady rigid aircraft at the same trim, where longitudinal and lateral motions
decouple (the aircraft is symmetric) and each kind is recognised by its eigenvector:

- longitudinal roots (airspeed ``u / V``, heave rate ``w / V``, pitch ``theta``): the two
  largest are the short period, the two smallest the phugoid;
- lateral roots (sideslip ``v / V``, roll ``phi``, yaw ``psi``): a complex pair is the Dutch
  roll; of the real roots the largest is the roll subsidence, the smallest the spiral.

Each of them is then found among the roots of the full model (elastic modes, apparent mass
and lag states included) as the root whose rigid-body part matches best, by a one-to-one
assignment on ``1 - MAC s + |lambda - lambda_ref| / |lambda_ref|``: MAC of the rigid-body
angles ``(phi, theta, psi, u / V, v / V, w / V)``, ``s`` the rigid-body states' participation
in the root (the sum of their participation factors ``|l_i r_i|``, left and right
eigenvectors). With unsteady lift a fast rigid-body mode can couple with the lag states into more
than one root (a complex roll subsidence, a short period split in two): the one with the
largest rigid-body part that stays nearest the quasi-steady root is named.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.optimize

from fusevib.aero.strip import GustModel, LiftModel
from fusevib.core.exceptions import ModelError
from fusevib.core.validation import ComplexArray, FloatArray
from fusevib.flight.assembly import FlightAssembly
from fusevib.structure.fe.aircraft_model import rigid_body_modes

if TYPE_CHECKING:
    from fusevib.flight.aircraft import FlyingAircraft

#: The rigid-body positions: the first three coordinates.
POSITIONS = (0, 1, 2)


class FlightModeKind(enum.Enum):
    """The classic flight modes."""

    SHORT_PERIOD = "short period"
    PHUGOID = "phugoid"
    ROLL = "roll subsidence"
    DUTCH_ROLL = "Dutch roll"
    SPIRAL = "spiral"


@dataclass(frozen=True)
class FlightMode:
    """One flight mode of the flying aircraft.

    Attributes
    ----------
    kind : FlightModeKind
    eigenvalue : complex
        The root ``lambda`` (1/s), ``Im >= 0``.
    natural_frequency_hz : float
        ``|lambda| / 2 pi`` (Hz).
    damped_frequency_hz : float
        ``Im lambda / 2 pi`` (Hz): 0 for a real root.
    damping_ratio : float
        ``-Re lambda / |lambda|`` (-): 1 for a stable real root, -1 for an unstable one.
    time_constant_s : float or None
        ``-1 / lambda`` (s) for a real root (negative: divergent, its e-folding time);
        None for an oscillatory one.
    """

    kind: FlightModeKind
    eigenvalue: complex
    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    time_constant_s: float | None

    @property
    def name(self) -> str:
        """The mode's name ("short period", ...)."""
        return self.kind.value


def _angles(vectors: ComplexArray, n: int, speed: float) -> ComplexArray:
    """Rigid-body angles ``(phi, theta, psi, u/V, v/V, w/V)`` of full-state eigenvectors."""
    rotations = vectors[3:6]
    rates = vectors[n : n + 3] / speed
    return np.asarray(np.vstack([rotations, rates]))


def motion_states(A: FloatArray, state_names: tuple[str, ...]) -> np.ndarray:
    """Return the states whose roots are the motion's: all but positions and gust filters.

    The three positions feed back into nothing (zero roots); the Küssner lag states and the
    Padé delay states are driven by the gusts only, not by the motion (their roots are their
    own poles). Dropping them leaves the other roots unchanged (the matrix is block
    triangular), which is checked.

    Parameters
    ----------
    A : ndarray, shape (n_states, n_states)
        The flying aircraft's state matrix.
    state_names : tuple of str
        Its state names (``rigid.ux`` first, ``kussner.*``, ``delay.*``).

    Returns
    -------
    ndarray of int
    """
    filters = [i for i, name in enumerate(state_names) if name.startswith(("kussner.", "delay."))]
    keep = np.setdiff1d(np.arange(A.shape[0]), [*POSITIONS, *filters])
    if np.any(A[:, list(POSITIONS)] != 0.0):
        raise ModelError("system: the aircraft's positions feed back; expected free flight")
    if np.any(A[np.ix_(np.asarray(filters, dtype=int), keep)] != 0.0):
        raise ModelError("system: the motion drives the gust filters' states; expected not")
    return keep


def _eig(
    A: FloatArray, state_names: tuple[str, ...]
) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
    """Motion roots (``Im >= 0``, not zero), right and left eigenvectors (full state, ``l^H r = 1``)."""
    keep = motion_states(A, state_names)
    reduced = A[np.ix_(keep, keep)]
    values, small_left, small = scipy.linalg.eig(reduced, left=True, right=True)
    vectors = np.zeros((A.shape[0], values.size), dtype=complex)
    vectors[keep] = small
    left = np.zeros_like(vectors)
    scale_lr = np.einsum("ik,ik->k", small_left.conj(), small)
    left[keep] = small_left / np.where(scale_lr != 0.0, scale_lr, 1.0).conj()
    scale = max(float(np.max(np.abs(values))), 1.0)
    live = (np.abs(values) > 1e-9 * scale) & (values.imag >= -1e-9 * np.abs(values))
    return values[live], vectors[:, live], left[:, live]


def _rigid_share(n: int, left: ComplexArray, right: ComplexArray) -> FloatArray:
    """Participation of the rigid-body states in each root (0 to 1).

    The participation factor of state ``i`` in root ``k`` is ``|l_ik r_ik|`` (left and right
    eigenvectors, ``l_k^H r_k = 1``): scale-free, it sums to one over the states. Here summed
    over the rigid-body attitudes and rates (the positions are out).
    """
    weights = np.abs(left.conj() * right)
    total = np.maximum(np.sum(weights, axis=0), np.finfo(float).tiny)
    rows = [3, 4, 5, *range(n, n + 6)]
    return np.asarray(np.sum(weights[rows], axis=0) / total)


def _reference(
    assembly: FlightAssembly, speed: float
) -> list[tuple[FlightModeKind, complex, ComplexArray]]:
    """Name the roots of the quasi-steady rigid aircraft at ``speed`` (module docstring)."""
    model = assembly.model
    R = rigid_body_modes(model)
    rigid = replace(
        assembly,
        basis=R,
        omega_rad_s=np.zeros(6),
        mass=np.asarray(R.T @ (model.structural.M @ R)),
        damping=np.zeros(6),
        lift=LiftModel.QUASI_STEADY,
        gust=GustModel.QUASI_STEADY,
        apparent_mass=False,
        delay_order=0,
        coordinate_names=assembly.coordinate_names[:6],
    )
    equations = rigid.matrices(speed)
    A = equations.A
    values, vectors, _ = _eig(A, equations.state_names)
    angles = _angles(vectors, 6, speed)
    longitudinal = np.sum(np.abs(angles[[1, 3, 5]]) ** 2, axis=0) >= np.sum(
        np.abs(angles[[0, 2, 4]]) ** 2, axis=0
    )
    named: list[tuple[FlightModeKind, complex, ComplexArray]] = []
    lon = np.flatnonzero(longitudinal)
    lon = lon[np.argsort(np.abs(values[lon]))]
    # The short period's and the phugoid's roots: a complex pair counts twice.
    count = [2 if abs(values[i].imag) > 1e-12 * abs(values[i]) else 1 for i in lon]
    seen = 0
    for i, c in zip(lon, count, strict=True):
        kind = FlightModeKind.PHUGOID if seen < 2 else FlightModeKind.SHORT_PERIOD
        named.append((kind, complex(values[i]), angles[:, i]))
        seen += c
    lat = np.flatnonzero(~longitudinal)
    real = [i for i in lat if abs(values[i].imag) <= 1e-12 * abs(values[i])]
    oscillatory = [i for i in lat if i not in real]
    for i in oscillatory:
        named.append((FlightModeKind.DUTCH_ROLL, complex(values[i]), angles[:, i]))
    real.sort(key=lambda i: abs(values[i]))
    for rank, i in enumerate(real):
        if rank == len(real) - 1:
            kind = FlightModeKind.ROLL
        elif rank == 0:
            kind = FlightModeKind.SPIRAL
        else:
            kind = FlightModeKind.DUTCH_ROLL  # an overdamped Dutch roll's real roots
        named.append((kind, complex(values[i]), angles[:, i]))
    return named


def _mode(kind: FlightModeKind, value: complex) -> FlightMode:
    magnitude = abs(value)
    is_real = abs(value.imag) <= 1e-9 * magnitude
    return FlightMode(
        kind=kind,
        eigenvalue=complex(value.real, 0.0) if is_real else value,
        natural_frequency_hz=magnitude / (2.0 * math.pi),
        damped_frequency_hz=0.0 if is_real else abs(value.imag) / (2.0 * math.pi),
        damping_ratio=-value.real / magnitude,
        time_constant_s=-1.0 / value.real if is_real else None,
    )


def flight_modes(aircraft: FlyingAircraft) -> tuple[FlightMode, ...]:
    """Name the flight modes of ``aircraft`` at its trim (see the module docstring).

    Parameters
    ----------
    aircraft : FlyingAircraft
        The linearised aircraft (:func:`fusevib.flight.aircraft.flying_aircraft`).

    Returns
    -------
    tuple of FlightMode
        In the order short period, phugoid, Dutch roll, roll subsidence, spiral (a real pair
        gives two entries of its kind).
    """
    speed = aircraft.airspeed_m_s
    reference = _reference(aircraft.assembly, speed)
    values, vectors, left = _eig(aircraft.system.A, aircraft.system.state_names)
    share = _rigid_share(aircraft.n_modes, left, vectors)
    angles = _angles(vectors, aircraft.n_modes, speed)
    norms = np.linalg.norm(angles, axis=0)
    parts = angles / np.where(norms > 0.0, norms, 1.0)
    cost = np.zeros((len(reference), values.size))
    for k, (_, value, vector) in enumerate(reference):
        unit = vector / max(float(np.linalg.norm(vector)), np.finfo(float).tiny)
        mac = np.abs(unit.conj() @ parts) ** 2
        distance = np.abs(values - value) / max(abs(value), np.finfo(float).tiny)
        cost[k] = 1.0 - mac * share + distance
    rows, cols = scipy.optimize.linear_sum_assignment(cost)
    found = {int(r): complex(values[c]) for r, c in zip(rows, cols, strict=True)}
    order = list(FlightModeKind)
    modes = [_mode(reference[k][0], found[k]) for k in sorted(found)]
    modes.sort(key=lambda mode: (order.index(mode.kind), -abs(mode.eigenvalue)))
    return tuple(modes)
