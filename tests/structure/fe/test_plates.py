"""Quad4 plate wings against closed forms, and the element's pitfalls guarded.

With Poisson's ratio 0 a cantilever plate strip bends as an Euler-Bernoulli beam of
EI = E c t^3 / 12 (no anticlastic coupling), and a slender strip twists as a Saint-Venant
bar of GJ = G c t^3 / 3 (thin rectangle, Roark), its clamped root adding a restraint that
fades as the span grows against the chord.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.sparse.linalg

from fusevib.analysis.modal import modal_analysis
from fusevib.core.exceptions import ValidationError
from fusevib.io.aircraft_file import DEFAULT_TOML, default_aircraft, parse_aircraft
from fusevib.structure.aircraft import SolidSection, SupportKind, WingStructure
from fusevib.structure.fe.aircraft_model import build_aircraft, describe_modes, rigid_body_modes
from fusevib.structure.fe.plates import plate_mesh
from fusevib.structure.fe.wing_fields import WingQuantity, WingSide, surface_strain, wing_field

BETA_L = np.array([1.8751040687119611, 4.6940911329741746])  # cos x cosh x = -1


def _cantilever_frequencies(
    span: float, chord: float, t: float, n_span: int, n_chord: int
) -> np.ndarray:
    solid = SolidSection(thickness=t, E=2e9, nu=0.0, rho=90.0)
    mesh = plate_mesh(0.0, span, chord, n_span, n_chord, solid)
    free = np.ones(mesh.K.shape[0], dtype=bool)
    for node in mesh.grid[0]:
        free[6 * node : 6 * node + 6] = False
    K, M = mesh.K[free][:, free].tocsc(), mesh.M[free][:, free].tocsc()
    values = scipy.sparse.linalg.eigsh(K, k=6, M=M, sigma=-1.0, v0=np.ones(K.shape[0]))[0]
    return np.sort(np.sqrt(np.abs(values))) / (2 * math.pi)


def test_plate_strip_bends_as_an_euler_bernoulli_beam() -> None:
    L, c, t, rho, E = 1.651, 0.65, 0.02, 90.0, 2e9
    f = _cantilever_frequencies(L, c, t, 60, 8)
    EI, m = E * c * t**3 / 12, rho * c * t
    exact = BETA_L**2 / (2 * math.pi) * math.sqrt(EI / (m * L**4))
    assert f[0] == pytest.approx(exact[0], rel=1e-3)
    assert f[2] == pytest.approx(exact[1], rel=1e-3)  # the 1st torsion mode lies between


def test_slender_plate_strip_twists_as_a_saint_venant_bar() -> None:
    L, c, t, rho, E = 3.3, 0.165, 0.004, 90.0, 2e9
    f = _cantilever_frequencies(L, c, t, 120, 8)
    GJ = E / 2 * c * t**3 / 3
    Ip = rho * (c * t**3 + t * c**3) / 12  # polar mass inertia per length
    torsion = 1 / (4 * L) * math.sqrt(GJ / Ip)
    nearest = f[np.argmin(np.abs(f - torsion))]
    assert nearest == pytest.approx(torsion, rel=1e-2)


def test_elements_thinner_than_the_plate_are_refused() -> None:
    solid = SolidSection(thickness=0.05, E=2e9, nu=0.3, rho=90.0)
    with pytest.raises(ValidationError, match=r"must be larger than the thickness 0.05 m"):
        plate_mesh(0.0, 1.0, 0.65, 40, 4, solid)


def test_plate_wing_toml_checks() -> None:
    narrow = DEFAULT_TOML.replace('structure = "beam"', 'structure = "plate"').replace(
        "chordwise_elements = 4 ", "chordwise_elements = 2 "
    )
    with pytest.raises(
        ValidationError,
        match=r"default, line \d+: wing.chordwise_elements: expected an integer from 4 "
        r"\(narrower plate strips are too flexible in torsion\) to 100, got 2",
    ):
        parse_aircraft(narrow, source="default")
    explicit = """
[wing]
structure = "plate"
[wing.section]
EI_flap = 960.0
EI_chord = 9.5e5
GJ = 1450.0
EA = 2.7e7
mass_per_length = 1.2
polar_inertia_per_length = 0.043
"""
    with pytest.raises(ValidationError, match=r"a plate wing needs a solid section"):
        parse_aircraft(explicit, source="plate.toml")
    unknown = DEFAULT_TOML.replace('structure = "beam"', 'structure = "shell"')
    with pytest.raises(ValidationError, match=r'wing.structure: expected "beam" or "plate"'):
        parse_aircraft(unknown)


def _plate_aircraft(kind: SupportKind, nu: float | None = None) -> object:
    base = default_aircraft()
    solid = base.wing.solid
    assert solid is not None
    if nu is not None:
        solid = dataclasses.replace(solid, nu=nu)
    wing = dataclasses.replace(
        base.wing, structure=WingStructure.PLATE, chordwise_elements=4, solid=solid
    )
    supports = dataclasses.replace(base.supports, kind=kind)
    return build_aircraft(dataclasses.replace(base, wing=wing, supports=supports))


def test_free_plate_aircraft_has_six_rigid_modes_and_its_mass() -> None:
    aircraft = _plate_aircraft(SupportKind.FREE)
    model = aircraft.structural  # type: ignore[attr-defined]
    modal = modal_analysis(model, n_modes=8)
    f = modal.natural_frequencies_hz
    assert np.all(f[:6] < 1e-3 * f[6])
    R = rigid_body_modes(aircraft)  # type: ignore[arg-type]
    rigid = R.T @ (model.M @ R)
    # 10 kg fuselage + two 2 kg wings (thesis Table 1): density chosen for 2 kg per wing.
    config = aircraft.config  # type: ignore[attr-defined]
    solid = config.wing.solid
    wings = 2 * solid.rho * solid.thickness * config.wing.chord * config.wing.semi_span
    assert np.allclose(np.diag(rigid)[:3], config.fuselage.mass + wings, rtol=1e-9)


def test_plate_aircraft_modes_are_named_and_strain_is_read_on_the_mid_chord() -> None:
    aircraft = _plate_aircraft(SupportKind.FIXED, nu=0.0)
    model = aircraft.structural  # type: ignore[attr-defined]
    modal = modal_analysis(model, n_modes=6)
    names = describe_modes(aircraft, modal.mode_shapes, modal.natural_frequencies_hz)  # type: ignore[arg-type]
    assert names[:2] == ("wing 1st bending, symmetric", "wing 1st bending, antisymmetric")
    assert "wing 1st torsion, symmetric" in names
    # Static tip load of 1 N spread over the tip chord: the mid-chord surface strain is the
    # beam's, -(t/2) (L - s) / EI, away from the root's boundary layer.
    config = aircraft.config  # type: ignore[attr-defined]
    n, across = config.wing.n_elements, config.wing.chordwise_elements + 1
    labels = model.dof_labels
    force = np.zeros(len(labels))
    for j in range(across):
        weight = 0.5 if j in (0, across - 1) else 1.0
        force[labels.index(f"R{n}c{j}.uz")] = weight / (across - 1)
    x = scipy.sparse.linalg.spsolve(model.K.tocsc(), force)
    solid, c, L = config.wing.solid, config.wing.chord, config.wing.semi_span
    EI = solid.E * c * solid.thickness**3 / 12
    stations = np.array([0.4, 0.8, 1.2])
    strain = surface_strain(aircraft, WingSide.RIGHT, stations, solid.thickness / 2) @ x  # type: ignore[arg-type]
    expected = -(solid.thickness / 2) * (L - stations) / EI
    assert np.allclose(strain, expected, rtol=2e-2)
    tip = wing_field(aircraft, WingSide.RIGHT, [L], WingQuantity.DEFLECTION) @ x  # type: ignore[arg-type]
    assert tip[0] == pytest.approx(L**3 / (3 * EI), rel=2e-2)
