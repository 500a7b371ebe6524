"""The aircraft description: section formulas, foundation springs, modal damping."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.aircraft import AircraftConfig, SectionProperties


def test_solid_section_formulas() -> None:
    s = SectionProperties.solid(chord=0.5, thickness=0.01, E=70e9, nu=0.33, rho=2700.0)
    assert s.EI_flap == pytest.approx(70e9 * 0.5 * 0.01**3 / 12)
    assert s.EI_chord == pytest.approx(70e9 * 0.01 * 0.5**3 / 12)
    torsion = s.GJ  # G J with J = c t^3 / 3 (1 - 0.63 t / c), G = E / (2 (1 + nu))
    assert torsion == pytest.approx(70e9 / 2.66 * 0.5 * 0.01**3 / 3 * (1 - 0.63 * 0.02))
    assert s.mass_per_length == pytest.approx(2700 * 0.005)


def test_foundation_springs_by_face_area() -> None:
    aircraft = default_aircraft()
    springs = aircraft.supports.face_springs(aircraft.fuselage)
    assert springs["z"] == pytest.approx(32506.0 * 3.048 * 0.323)
    assert springs["y"] == pytest.approx(29818.0 * 3.048 * 0.323)
    assert springs["ry"] == pytest.approx(32506.0 * 0.323 * 3.048**3 / 12)


OMEGA = np.array([0.0, 2.0, 10.0, 300.0])  # rad/s: a rigid-body mode, then elastic modes


def _aircraft(**changes: object) -> AircraftConfig:
    return dataclasses.replace(default_aircraft(), **changes)  # type: ignore[arg-type]


def test_modal_damping_ratio_on_every_elastic_mode_none_on_a_rigid_body_mode() -> None:
    config = _aircraft(damping_ratio=0.03)
    assert np.array_equal(config.damping_ratios(OMEGA), [0.0, 0.03, 0.03, 0.03])
    assert np.allclose(config.damped_frequencies(OMEGA), OMEGA * np.sqrt(1.0 - 0.03**2))


def test_rayleigh_damping_ratios_are_alpha_over_omega_plus_beta_omega_halved() -> None:
    alpha, beta = 0.5, 1e-2
    config = _aircraft(rayleigh=(alpha, beta))
    # 2 zeta omega = alpha + beta omega^2: the rigid-body mode gets alpha, and no ratio.
    assert np.allclose(config.modal_damping(OMEGA), alpha + beta * OMEGA**2)
    elastic = OMEGA[1:]
    zeta = config.damping_ratios(OMEGA)
    assert zeta[0] == 0.0
    assert np.allclose(zeta[1:], (alpha / elastic + beta * elastic) / 2.0, rtol=1e-14)
    assert zeta[-1] > 1.0  # 300 rad/s is overdamped: it does not oscillate
    damped = config.damped_frequencies(OMEGA)
    assert damped[-1] == 0.0
    assert np.allclose(damped[1:3], elastic[:2] * np.sqrt(1.0 - zeta[1:3] ** 2))
