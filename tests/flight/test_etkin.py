"""The flying aircraft's rigid-body roots against Etkin & Reid's classic approximations (issue 18).

:func:`fusevib.flight.aircraft.flying_aircraft` (rigid, quasi-steady lift and gusts, no
apparent mass) builds its state space from the FE model, the strips and the tails;
:mod:`fusevib.flight.stability` computes the stability derivatives independently, from the
geometry, and the short-period, roll-subsidence and Dutch-roll approximations of Etkin & Reid
(*Dynamics of Flight: Stability and Control*, 3rd ed., Wiley 1996, ch. 6). The
issue asks for agreement within 2 %, on ``flight.toml``'s UAV (25 m/s, 100 m). The
approximations hold there because the modes are far apart: the phugoid (0.28 rad/s) is 50
times slower than the short period, and the roll subsidence (50 1/s) is ten times faster than
the Dutch roll.

Beyond the issue, the full linear rigid-body equations from the same derivatives (Etkin &
Reid sec. 4.9: :func:`~fusevib.flight.stability.longitudinal_matrix`,
:func:`~fusevib.flight.stability.lateral_matrix`) must give every non-zero rigid-body root of
the model, the phugoid and the spiral included, within 0.5 %. They agree to round-off: both
tilt each wing strip's trim lift by the inflow at its quarter chord (``X_q = 0``, the lift's
Kutta-Joukowski point).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fusevib.aero.strip import GustModel, LiftModel
from fusevib.flight.aircraft import flying_aircraft
from fusevib.flight.stability import (
    StabilityDerivatives,
    dutch_roll_roots,
    lateral_matrix,
    longitudinal_matrix,
    roll_subsidence_root,
    short_period_roots,
    stability_derivatives,
)
from fusevib.io.aircraft_file import FLIGHT_TOML, read_aircraft
from fusevib.structure.aircraft import AircraftConfig

FLYING = read_aircraft(FLIGHT_TOML)
TOLERANCE = 0.02  # issue 18: "within 2 %"


def _roots(aircraft: AircraftConfig) -> np.ndarray:
    flying = flying_aircraft(
        aircraft,
        rigid=True,
        lift=LiftModel.QUASI_STEADY,
        gust=GustModel.QUASI_STEADY,
        apparent_mass=False,
    )
    return np.linalg.eigvals(flying.system.A)


def _match(roots: np.ndarray, expected: complex) -> complex:
    """The root nearest ``expected``, which must be the only one within 20 % of it."""
    distance = np.abs(roots - expected) / abs(expected)
    order = np.argsort(distance)
    nearest = roots[order[0]]
    others = [r for r in roots[order[1:]] if abs(r - np.conj(nearest)) > 1e-9 * abs(nearest)]
    assert min(abs(r - expected) for r in others) > 0.2 * abs(expected)
    return complex(nearest)


def _check(roots: np.ndarray, d: StabilityDerivatives) -> dict[str, float]:
    """Relative error of the model's root nearest each approximation's root."""
    short = short_period_roots(d)
    # A complex pair: its upper root; two subsidences (a small static margin): both.
    expected = {"short period": complex(short[-1])} if short[-1].imag > 0.0 else {
        "short period (fast)": complex(short[0]),
        "short period (slow)": complex(short[1]),
    }  # fmt: skip
    expected["roll subsidence"] = complex(roll_subsidence_root(d))
    expected["Dutch roll"] = complex(dutch_roll_roots(d)[-1])
    return {name: abs(_match(roots, root) - root) / abs(root) for name, root in expected.items()}


def test_short_period_roll_and_dutch_roll_within_2_percent() -> None:
    d = stability_derivatives(FLYING)
    assert short_period_roots(d)[-1].imag > 0.0  # the short period oscillates
    errors = _check(_roots(FLYING), d)
    assert max(errors.values()) < TOLERANCE, errors


def test_at_another_airspeed_and_tail() -> None:
    """40 m/s, and a tail 0.42 m^2 instead of 0.54 (static margin 3.0 %): the same agreement."""
    assert FLYING.flight is not None
    assert FLYING.horizontal_tail is not None
    other = dataclasses.replace(
        FLYING,
        flight=dataclasses.replace(FLYING.flight, airspeed_m_s=40.0),
        horizontal_tail=dataclasses.replace(FLYING.horizontal_tail, area_m2=0.42),
    )
    d = stability_derivatives(other)
    assert 0.0 < d.static_margin < 0.05
    errors = _check(_roots(other), d)
    assert max(errors.values()) < TOLERANCE, errors


def test_every_rigid_body_root_against_the_full_linear_equations() -> None:
    roots = _roots(FLYING)
    d = stability_derivatives(FLYING)
    longitudinal = np.linalg.eigvals(longitudinal_matrix(d))
    lateral = np.linalg.eigvals(lateral_matrix(d))
    assert longitudinal.size + lateral.size == 8  # short period, phugoid, roll, Dutch, spiral

    def errors(etkin: np.ndarray) -> list[float]:
        return [abs(_match(roots, complex(root)) - root) / abs(root) for root in etkin]

    # The same equations, laterally and longitudinally: round-off.
    assert max(errors(lateral)) < 1e-10, errors(lateral)
    assert max(errors(longitudinal)) < 1e-10, errors(longitudinal)
    # The model's other roots: the positions and the heading (zero), and the Pade delays of
    # the gust to the tails, which the motion does not feed.
    flying = flying_aircraft(
        FLYING, rigid=True, lift=LiftModel.QUASI_STEADY, gust=GustModel.QUASI_STEADY,
        apparent_mass=False, delay_order=0,
    )  # fmt: skip
    undelayed = np.linalg.eigvals(flying.system.A)
    assert np.sum(np.abs(undelayed) < 1e-9) == 4
    assert np.sum(np.abs(undelayed) >= 1e-9) == 8


def test_the_model_names_its_modes_as_etkin_would() -> None:
    """flight_modes' short period, roll and Dutch roll are the roots nearest the approximations."""
    from fusevib.flight.modes import FlightModeKind

    flying = flying_aircraft(
        FLYING, rigid=True, lift=LiftModel.QUASI_STEADY, gust=GustModel.QUASI_STEADY,
        apparent_mass=False,
    )  # fmt: skip
    named = {mode.kind: mode.eigenvalue for mode in flying.flight_modes()}
    d = stability_derivatives(FLYING)
    expected = {
        FlightModeKind.SHORT_PERIOD: complex(short_period_roots(d)[-1]),
        FlightModeKind.ROLL: complex(roll_subsidence_root(d)),
        FlightModeKind.DUTCH_ROLL: complex(dutch_roll_roots(d)[-1]),
    }
    for kind, root in expected.items():
        value = complex(named[kind])
        value = value if value.imag * root.imag >= 0.0 else value.conjugate()
        assert abs(value - root) / abs(root) < TOLERANCE, kind
