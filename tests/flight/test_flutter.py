"""Flutter of the flying aircraft: a flying Goland wing on a heavy fuselage is the clamped one."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fusevib.aero.flutter import flutter_sweep
from fusevib.aero.strip import GustModel, LiftModel, aeroelastic_wing
from fusevib.core.exceptions import ValidationError
from fusevib.flight.aircraft import flying_aircraft
from fusevib.flight.flutter import aircraft_flutter_sweep, flight_flutter_sweep
from fusevib.io.aircraft_file import parse_aircraft
from fusevib.structure.fe.aircraft_model import build_aircraft
from tests.aero.goland import GOLAND_TOML
from tests.flight.configs import FLYING, goland_in_flight

SPEEDS = np.linspace(100.0, 160.0, 4)


def test_a_goland_wing_on_a_massive_fuselage_flutters_as_the_clamped_one() -> None:
    # A fuselage of 1e7 kg and 1e8 kg m^2 does not move: the free aircraft's elastic modes
    # are the cantilever's, and its flutter point the clamped wing's (an independent model:
    # fusevib.aero.strip and fusevib.aero.flutter, checked against Goland 1945 in tests/aero).
    goland = parse_aircraft(GOLAND_TOML, source="goland.toml")
    clamped = flutter_sweep(
        aeroelastic_wing(build_aircraft(goland), air_density=1.225, n_modes=4), SPEEDS
    )
    flying = goland_in_flight(120.0)
    aircraft = flying_aircraft(
        flying, n_modes=10, lift=LiftModel.WAGNER, gust=GustModel.QUASI_STEADY, delay_order=0
    )
    sweep = flight_flutter_sweep(aircraft, SPEEDS)
    assert sweep.eigenvalues.shape == (SPEEDS.size, 4)  # the four elastic modes are tracked
    assert sweep.flutter_speed_m_s == pytest.approx(clamped.flutter_speed_m_s, rel=1e-4)
    assert sweep.flutter_frequency_hz == pytest.approx(clamped.flutter_frequency_hz, rel=1e-4)
    assert sweep.divergence_speed_m_s is None


def test_the_spiral_mode_is_not_divergence() -> None:
    # The UAV's spiral mode is a slow positive real root at every speed: flight mechanics.
    aircraft = flying_aircraft(FLYING, n_modes=10)
    spiral = {mode.name: mode for mode in aircraft.flight_modes()}["spiral"]
    assert spiral.eigenvalue.real > 0.0
    sweep = flight_flutter_sweep(aircraft, [20.0, 30.0])
    assert sweep.divergence_speed_m_s is None
    with pytest.raises(ValidationError, match="speeds_m_s: expected strictly increasing"):
        flight_flutter_sweep(aircraft, [30.0, 20.0])
    rigid = flying_aircraft(FLYING, rigid=True)
    with pytest.raises(ValidationError, match="aircraft: expected elastic modes"):
        flight_flutter_sweep(rigid, [20.0, 30.0])


def test_an_aircraft_s_sweep_follows_its_supports() -> None:
    # On its supports the wing is swept as fusevib.aero's aeroelastic wing; in flight the
    # flying aircraft with its rigid-body modes free and n_modes elastic ones tracked.
    goland = parse_aircraft(GOLAND_TOML, source="goland.toml")
    on_supports = aircraft_flutter_sweep(goland, SPEEDS, n_modes=4, air_density_kg_m3=1.225)
    clamped = flutter_sweep(
        aeroelastic_wing(build_aircraft(goland), air_density=1.225, n_modes=4), SPEEDS
    )
    np.testing.assert_array_equal(on_supports.eigenvalues, clamped.eigenvalues)
    flying = aircraft_flutter_sweep(FLYING, [20.0, 30.0], n_modes=4, air_density_kg_m3=1.0)
    direct = flight_flutter_sweep(
        flying_aircraft(
            replace(FLYING, flight=replace(FLYING.flight, density_kg_m3=1.0)), n_modes=10
        ),
        [20.0, 30.0],
    )
    np.testing.assert_array_equal(flying.eigenvalues, direct.eigenvalues)
    assert flying.air_density == 1.0
    with pytest.raises(ValidationError, match=r"n_modes: expected an integer from 1 to \d+"):
        aircraft_flutter_sweep(FLYING, [20.0, 30.0], n_modes=0)
    with pytest.raises(ValidationError, match="air_density_kg_m3: expected a positive"):
        aircraft_flutter_sweep(goland, SPEEDS, air_density_kg_m3=-1.0)
