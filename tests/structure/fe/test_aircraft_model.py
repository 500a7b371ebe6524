"""The FE aircraft against closed forms: cantilever beams, rigid-body mass, springs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.aircraft import PointMass, SectionProperties, SupportKind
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


# An explicit uniform section given in TOML, the fuselage clamped: two cantilever wings.
FIXED_TOML = """
[wing]
semi_span = 1.651
chord = 0.65
n_elements = {n}
[wing.section]
EI_flap = 960.0
EI_chord = 9.5e5
GJ = 1450.0
EA = 2.7e7
mass_per_length = 1.2
polar_inertia_per_length = 0.043
[supports]
kind = "fixed"
"""


def _cantilever_frequencies(n_elements: int) -> tuple[np.ndarray, float]:
    """First three flap frequencies and the first torsion frequency (Hz) of the FE wings."""
    from fusevib.io.aircraft_file import parse_aircraft

    aircraft = build_aircraft(parse_aircraft(FIXED_TOML.format(n=n_elements)))
    modal = modal_analysis(aircraft.structural, n_modes=16)
    f = modal.natural_frequencies_hz
    names = describe_modes(aircraft, modal.mode_shapes, f)
    flap = [f[names.index(f"wing {o} bending, symmetric")] for o in ("1st", "2nd", "3rd")]
    torsion = f[names.index("wing 1st torsion, symmetric")]
    # Mirror pairs: each symmetric mode has an antisymmetric twin at the same frequency.
    twin = f[names.index("wing 1st bending, antisymmetric")]
    assert twin == pytest.approx(flap[0], rel=1e-9)
    return np.array(flap), float(torsion)


def _closed_forms() -> tuple[np.ndarray, float]:
    L, EI, m, GJ, Ip = 1.651, 960.0, 1.2, 1450.0, 0.043
    flap = BETA_L**2 / (2 * math.pi) * math.sqrt(EI / (m * L**4))
    # Uniform clamped-free shaft: omega_1 = (pi / 2L) sqrt(GJ / I_p).
    torsion = 1.0 / (4 * L) * math.sqrt(GJ / Ip)
    return flap, torsion


def test_fixed_aircraft_wings_match_euler_bernoulli_and_torsion_closed_forms() -> None:
    flap, torsion = _cantilever_frequencies(30)
    flap_exact, torsion_exact = _closed_forms()
    assert np.all(np.abs(flap / flap_exact - 1.0) < 1e-2)
    assert abs(torsion / torsion_exact - 1.0) < 2e-2


def test_cantilever_frequencies_converge_with_the_mesh() -> None:
    flap_exact, torsion_exact = _closed_forms()
    errors = []
    for n in (5, 10, 20, 40):
        flap, torsion = _cantilever_frequencies(n)
        errors.append(np.r_[flap / flap_exact - 1.0, torsion / torsion_exact - 1.0])
    table = np.array(errors)  # signed relative differences from the closed forms
    # Bending converges to the Timoshenko beam's values, a little below Euler-Bernoulli (shear
    # and rotary inertia: -0.013 %, -0.087 %, -0.21 % here); torsion to its closed form. Each
    # halving of the element size shrinks the change by more than three (h^2 convergence).
    changes = np.abs(np.diff(table, axis=0))
    assert np.all(changes[1:] < changes[:-1] / 3.0)
    assert np.all(np.abs(table[-1]) < 1e-2)
    assert abs(table[-1, 3]) < 1e-4


def test_free_aircraft_mass_and_inertia_are_the_sum_of_the_parts() -> None:
    from fusevib.structure.fe.aircraft_model import rigid_body_modes

    config = _with(SupportKind.FREE)
    aircraft = build_aircraft(config)  # type: ignore[arg-type]
    R = rigid_body_modes(aircraft)
    rigid = R.T @ (aircraft.structural.M @ R)
    wing, fus = config.wing, config.fuselage  # type: ignore[attr-defined]
    m, L, half, Ip = (
        wing.section.mass_per_length,
        wing.semi_span,
        0.5 * fus.width,
        wing.section.polar_inertia_per_length,
    )
    wings = 2 * m * L
    # Each wing is a line mass from |y| = half to half + L: int m y^2 dy about x and about z.
    second_moment = 2 * m * ((half + L) ** 3 - half**3) / 3.0
    # Its sections' own inertia: the polar inertia about the span (pitch), split between the
    # flap rotary inertia (about x, roll) and the chord one (about z, yaw) by EI_flap : EI_chord.
    flap_share = wing.section.EI_flap / (wing.section.EI_flap + wing.section.EI_chord)
    ixx, iyy, izz = fus.inertia
    assert np.allclose(np.diag(rigid)[:3], fus.mass + wings, rtol=1e-9)
    assert rigid[3, 3] == pytest.approx(ixx + second_moment + 2 * L * Ip * flap_share, rel=1e-9)
    assert rigid[4, 4] == pytest.approx(iyy + 2 * L * Ip, rel=1e-9)
    assert rigid[5, 5] == pytest.approx(
        izz + second_moment + 2 * L * Ip * (1 - flap_share), rel=1e-9
    )


def test_default_aircraft_modes_have_distinct_names() -> None:
    """On its elastic supports every one of the lowest 14 modes gets its own description:
    the wing modes coupled with fuselage motion say so, and are numbered by their nodes."""
    aircraft = build_aircraft(default_aircraft())
    modal = modal_analysis(aircraft.structural, n_modes=14)
    names = describe_modes(aircraft, modal.mode_shapes, modal.natural_frequencies_hz)
    assert len(set(names)) == len(names), names
    assert "wing 2nd bending, antisymmetric, against fuselage roll (rx)" in names
    assert "wing 1st bending, symmetric, against fuselage heave (z)" in names
