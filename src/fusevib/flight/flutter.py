"""Flutter and divergence of the flying aircraft: the p method over a speed sweep.

:func:`fusevib.aero.flutter.flutter_sweep` takes any object with ``state_matrix(V)``,
``n_modes`` (its first states are the modal coordinates) and ``air_density``, but it reads
every positive real root as a divergence. On a flying aircraft the positions give zero roots
(and round-off makes them ``+-1e-15``) and the spiral mode is often a slow positive real root:
flight mechanics, not aeroelastic divergence. :func:`flight_flutter_sweep` therefore

- drops the three positions (nothing depends on them) and the gust filters' states
  (Küssner, Padé: driven by the gusts alone, their roots are their own poles) and orders the
  states so that the elastic modes come first: those are the tracked modes (their coupling with the rigid-body
  motion, body-freedom flutter included, is in the roots);
- counts a positive real root as divergence only when the elastic states participate in it
  more than the rigid-body ones (participation factors ``|l_i r_i|``, left and right
  eigenvectors).

The sweep itself, the tracking, the flutter crossing and its refinement, is
:func:`fusevib.aero.flutter.flutter_sweep`, given that divergence test; the airspeed of each
point re-trims the aircraft (:meth:`FlyingAircraft.state_matrix`).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import scipy.linalg

from fusevib.aero.flutter import FlutterResult, flutter_sweep, is_real_root
from fusevib.aero.strip import LiftModel, aeroelastic_wing
from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray, as_enum, as_scalar
from fusevib.flight.aircraft import N_RIGID, FlyingAircraft, flying_aircraft
from fusevib.flight.modes import motion_states
from fusevib.loads.aero import SEA_LEVEL_DENSITY
from fusevib.structure.aircraft import AircraftConfig, SupportKind
from fusevib.structure.fe.aircraft_model import build_aircraft


class _ElasticFirst:
    """The flying aircraft's state matrix without positions, elastic coordinates first."""

    def __init__(self, aircraft: FlyingAircraft) -> None:
        self.aircraft = aircraft
        n = aircraft.n_modes
        system = aircraft.system
        elastic = [*range(N_RIGID, n), *range(n + N_RIGID, 2 * n)]
        rigid = [3, 4, 5, *range(n, n + N_RIGID)]
        # The gust filters (Küssner, Padé) have their own roots and no motion: left out.
        lags = [i for i in motion_states(system.A, system.state_names) if i >= 2 * n]
        self.order = np.array([*elastic, *rigid, *lags])
        self.n_modes = n - N_RIGID
        self.n_elastic_states = 2 * self.n_modes
        self.air_density = aircraft.air_density

    def state_matrix(self, airspeed_m_s: float) -> FloatArray:
        A = self.aircraft.state_matrix(airspeed_m_s)
        return np.asarray(A[np.ix_(self.order, self.order)])

    def diverged(self, airspeed_m_s: float) -> bool:
        """Whether a positive real root is mostly elastic at ``airspeed_m_s``."""
        A = self.state_matrix(airspeed_m_s)
        if not any(is_real_root(complex(v)) and v.real > 0.0 for v in np.linalg.eigvals(A)):
            return False
        values, left, right = scipy.linalg.eig(A, left=True, right=True)  # type: ignore[misc]
        weights = np.abs(left.conj() * right)
        share = np.sum(weights[: self.n_elastic_states], axis=0) / np.maximum(
            np.sum(weights[: self.n_elastic_states + 9], axis=0), np.finfo(float).tiny
        )
        return any(
            is_real_root(complex(v)) and v.real > 0.0 and s > 0.5
            for v, s in zip(values, share, strict=True)
        )


def flight_flutter_sweep(aircraft: FlyingAircraft, speeds_m_s: Any) -> FlutterResult:
    """Sweep the airspeed of the flying aircraft: V-g, V-f, flutter, divergence.

    Parameters
    ----------
    aircraft : FlyingAircraft
        With elastic modes (not ``rigid=True``).
    speeds_m_s : array_like, shape (n_speeds,)
        Airspeeds (m/s), positive and strictly increasing, at least two. Each is a re-trimmed
        level flight.

    Returns
    -------
    FlutterResult
        Tracked elastic modes (``n_modes - 6`` of them); see the module docstring.
    """
    view = _ElasticFirst(aircraft)
    if view.n_modes < 1:
        raise ValidationError("aircraft: expected elastic modes (rigid=False), got none")
    return flutter_sweep(view, speeds_m_s, diverged=view.diverged)


def aircraft_flutter_sweep(
    aircraft: AircraftConfig,
    speeds_m_s: Any,
    *,
    n_modes: int = 8,
    lift: LiftModel | str = LiftModel.WAGNER,
    air_density_kg_m3: float | None = None,
) -> FlutterResult:
    """Sweep the airspeed of an aircraft as its configuration describes it.

    A flying aircraft (``supports.kind`` FLIGHT with a ``flight`` condition) is re-trimmed at
    each speed with its six rigid-body modes free, and ``n_modes`` elastic modes are tracked
    (:func:`flight_flutter_sweep`). Any other aircraft's wing is swept on its supports with its
    ``n_modes`` lowest structural modes (:func:`fusevib.aero.strip.aeroelastic_wing`,
    :func:`fusevib.aero.flutter.flutter_sweep`).

    Parameters
    ----------
    aircraft : AircraftConfig
        With beam wings.
    speeds_m_s : array_like, shape (n_speeds,)
        Airspeeds (m/s), positive and strictly increasing, at least two.
    n_modes : int, default 8
        Modes tracked: elastic ones in flight, structural ones otherwise.
    lift : LiftModel or str, default WAGNER
        The wing's circulatory lift.
    air_density_kg_m3 : float, optional
        Air density (kg/m^3). Default: the ``flight`` condition's, else ISA sea level (1.225).

    Returns
    -------
    FlutterResult

    Raises
    ------
    ValidationError
        If ``n_modes`` is outside what the model has, or another argument is out of range.
    """
    lift = as_enum(lift, LiftModel, "lift")
    rho = (
        None
        if air_density_kg_m3 is None
        else as_scalar(air_density_kg_m3, "air_density_kg_m3", positive=True, unit="kg/m^3")
    )
    if aircraft.supports.kind is SupportKind.FLIGHT and aircraft.flight is not None:
        if rho is not None:
            flight = dataclasses.replace(aircraft.flight, density_kg_m3=rho)
            aircraft = dataclasses.replace(aircraft, flight=flight)
        # flying_aircraft keeps the six rigid-body modes and at most n_dof - 1 modes in all
        most = build_aircraft(aircraft).structural.n_dof - N_RIGID - 1
        integer = isinstance(n_modes, int) and not isinstance(n_modes, bool)
        if not integer or not 1 <= n_modes <= most:
            raise ValidationError(
                f"n_modes: expected an integer from 1 to {most} (elastic modes of the flying "
                f"aircraft), got {n_modes!r}"
            )
        flying = flying_aircraft(aircraft, n_modes=N_RIGID + n_modes, lift=lift)
        return flight_flutter_sweep(flying, speeds_m_s)
    model = build_aircraft(aircraft)
    wing = aeroelastic_wing(
        model,
        air_density=SEA_LEVEL_DENSITY if rho is None else rho,
        n_modes=n_modes,
        lift=lift,
    )
    return flutter_sweep(wing, speeds_m_s)
