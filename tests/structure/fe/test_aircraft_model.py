"""The FE aircraft against closed forms: cantilever beams, rigid-body mass, springs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.structure.aircraft import PointMass, SectionProperties, SupportKind, default_aircraft
from fusevib.structure.fe.aircraft_model import build_aircraft, describe_modes
from fusevib.structure.fe.beams import beam_mesh

# Euler-Bernoulli cantilever: beta_n L, roots of cos(x) cosh(x) = -1.
BETA_L = np.array([1.8751040687119611, 4.6940911329741746, 7.8547574382376126])


def _with(kind: SupportKind, **wing_changes: object) -> object:
    base = default_aircraft()
    wing = dataclasses.replace(base.wing, **wing_changes) if wing_changes else base.wing
    return dataclasses.replace(
        base, wing=wing, supports=dataclasses.replace(base.supports, kind=kind)
    )


def test_single_wing_is_a_cantilever() -> None:
    wing = default_aircraft().wing
    s, L = wing.section, wing.semi_span
    mesh = beam_mesh([0, 0, 0], [0, L, 0], 40, s, flap_axis=[0, 0, 1])
    free = np.ones(mesh.K.shape[0], dtype=bool)
    free[:6] = False
    from scipy.sparse.linalg import eigsh

    vals = eigsh(mesh.K[free][:, free], k=6, M=mesh.M[free][:, free], sigma=-1.0)[0]
    f = np.sort(np.sqrt(vals)) / (2 * math.pi)
    flap = BETA_L**2 / (2 * math.pi) * math.sqrt(s.EI_flap / (s.mass_per_length * L**4))
    torsion = np.array([1, 3]) / (4 * L) * math.sqrt(s.GJ / s.polar_inertia_per_length)
    # Timoshenko elements: a little below Euler-Bernoulli (shear), converging with the mesh.
    assert np.allclose(f[[0, 2]], flap[:2], rtol=2e-3)
    assert f[1] == pytest.approx(torsion[0], rel=1e-3)
    mass_z = np.zeros(mesh.K.shape[0])
    mass_z[2::6] = 1.0
    assert mass_z @ mesh.M @ mass_z == pytest.approx(s.mass_per_length * L, rel=1e-12)


def test_fixed_fuselage_gives_two_cantilever_wings() -> None:
    aircraft = build_aircraft(_with(SupportKind.FIXED))  # type: ignore[arg-type]
    modal = modal_analysis(aircraft.structural, n_modes=4)
    s, L = aircraft.config.wing.section, aircraft.config.wing.semi_span
    flap1 = BETA_L[0] ** 2 / (2 * math.pi) * math.sqrt(s.EI_flap / (s.mass_per_length * L**4))
    assert np.allclose(modal.natural_frequencies_hz[:2], flap1, rtol=2e-3)
    names = describe_modes(aircraft, modal.mode_shapes, modal.natural_frequencies_hz)
    assert set(names[:2]) == {"wing 1st bending, symmetric", "wing 1st bending, antisymmetric"}


def test_free_aircraft_has_six_rigid_modes_and_the_empty_weight() -> None:
    aircraft = build_aircraft(_with(SupportKind.FREE))  # type: ignore[arg-type]
    modal = modal_analysis(aircraft.structural, n_modes=8)
    f = modal.natural_frequencies_hz
    assert np.all(f[:6] < 1e-3 * f[6])
    # Rigid heave: every z translation 1. Its mass is the aircraft's: 2 + 2 + 10 = 14 kg, the
    # thesis's standard empty weight (Table 5).
    labels = aircraft.structural.dof_labels
    heave = np.array([1.0 if label.endswith(".uz") else 0.0 for label in labels])
    assert heave @ aircraft.structural.M @ heave == pytest.approx(14.0, rel=1e-4)


def test_elastic_supports_on_a_stiff_aircraft_are_springs_under_14_kg() -> None:
    stiff = SectionProperties(
        1e12, 1e12, 1e12, 1e12, default_aircraft().wing.section.mass_per_length, 1e-3
    )
    config = _with(SupportKind.ELASTIC, section=stiff)
    aircraft = build_aircraft(config)  # type: ignore[arg-type]
    modal = modal_analysis(aircraft.structural, n_modes=6)
    springs = config.supports.face_springs(config.fuselage)  # type: ignore[attr-defined]
    mass = 2 * stiff.mass_per_length * config.wing.semi_span + 10.0  # type: ignore[attr-defined]
    f = modal.natural_frequencies_hz
    names = describe_modes(aircraft, modal.mode_shapes, f)
    assert names[0] == "rigid-body fore-aft (x)"  # the foundation does not resist x
    heave = f[names.index("fuselage heave (z)")]
    side = f[names.index("fuselage side (y)")]
    assert heave == pytest.approx(math.sqrt(springs["z"] / mass) / (2 * math.pi), rel=1e-3)
    assert side == pytest.approx(math.sqrt(springs["y"] / mass) / (2 * math.pi), rel=1e-3)


def test_point_mass_adds_mass() -> None:
    base = default_aircraft()
    config = dataclasses.replace(base, point_masses=(PointMass("battery", 1.5, (0.3, 0.0, -0.05)),))
    aircraft = build_aircraft(config)
    labels = aircraft.structural.dof_labels
    heave = np.array([1.0 if label.endswith(".uz") else 0.0 for label in labels])
    assert heave @ aircraft.structural.M @ heave == pytest.approx(15.5, rel=1e-4)
