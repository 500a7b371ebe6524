"""The aircraft description: section formulas and foundation springs."""

from __future__ import annotations

import pytest

from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.aircraft import SectionProperties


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
