"""The ``modal`` reconstruction and the thesis's correction factor."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

from fusevib.core.exceptions import ValidationError
from fusevib.sensing.mode_basis import ModeBasis
from fusevib.sensing.piezo import PatchLayout, patch_voltages
from fusevib.sensing.reconstruction import (
    Boundary,
    Method,
    ThesisCorrection,
    reconstruct,
)


def test_uniform_beam_modes_are_the_textbook_ones() -> None:
    """Cantilever modes: phi(L) = 2 (-1)^(n+1), phi'(0) = 0, and mass-orthogonal."""
    layout = PatchLayout.uniform(0.0, 2.0, 200, h_b=0.01)
    basis = ModeBasis.uniform_beam(layout, 1, 6)
    assert np.allclose(basis.deflection[-1], 2.0 * (-1.0) ** np.arange(6), atol=1e-9)
    assert np.allclose(basis.deflection[0], 0.0, atol=1e-12)
    assert np.allclose(basis.slope[0], 0.0, atol=1e-9)
    # int_0^L phi_r phi_s dx = L delta_rs (Meirovitch's normalisation of this form).
    gram = scipy.integrate.simpson(
        basis.deflection[:, :, None] * basis.deflection[:, None, :], x=layout.boundaries, axis=0
    )
    assert np.allclose(gram, 2.0 * np.eye(6), atol=1e-6)
    clamped = ModeBasis.uniform_beam(layout, 2, 6)
    assert np.allclose(clamped.deflection[[0, -1]], 0.0, atol=1e-9)
    assert np.allclose(clamped.slope[[0, -1]], 0.0, atol=1e-7)


def test_modal_method_recovers_a_shape_made_of_its_modes() -> None:
    layout = PatchLayout.uniform(0.0, 1.651, 30, h_b=0.02)
    basis = ModeBasis.uniform_beam(layout, 1, 5)
    q = np.array([[1e-2, -3e-3, 5e-4, 0.0, 1e-4], [2e-3, 0.0, 0.0, 0.0, 0.0]])  # two samples
    voltages = patch_voltages(q @ basis.slope.T, layout)
    rebuilt = reconstruct(voltages, layout, method=Method.MODAL, modes=basis)
    assert np.allclose(rebuilt.deflection, q @ basis.deflection.T, rtol=1e-10, atol=1e-15)


def test_modal_method_on_a_static_tip_load_needs_enough_modes() -> None:
    """w = P x^2 (3L - x) / 6EI is a sum over all cantilever modes: the fit converges with N."""
    L, EI, P = 1.651, 960.0, 10.0
    layout = PatchLayout.uniform(0.0, L, 30, h_b=0.02)
    x = layout.boundaries
    w = P * x**2 * (3 * L - x) / (6 * EI)
    voltages = patch_voltages((P * x * (2 * L - x) / (2 * EI))[None, :], layout)
    errors = []
    for n in (2, 4, 8):
        basis = ModeBasis.uniform_beam(layout, 1, n)
        rebuilt = reconstruct(voltages, layout, method=Method.MODAL, modes=basis).deflection[0]
        errors.append(np.max(np.abs(rebuilt - w)) / w.max())
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-2


def test_thesis_correction_adds_the_appendix_b_slopes() -> None:
    layout = PatchLayout.uniform(0.0, 1.651, 30, h_b=0.0206961)
    voltages = np.linspace(-1.0, 1.0, 30)[None, :]
    plain = reconstruct(voltages, layout, method=Method.THESIS).deflection[0]
    corrected = reconstruct(
        voltages, layout, method=Method.THESIS, correction=ThesisCorrection(divisor=2.0)
    ).deflection[0]
    # By hand: segment slopes a_i, then a_17..a_30 += a_16 or a_17 (Appendix B) / 2; z = cumsum.
    a = -2.0 * voltages[0] / (2e-3**2 + 2e-3 * 0.0206961 * 0.4e9)
    fixed = a.copy()
    for patch in range(17, 31):
        reference = 16 if patch in (17, 18, 19, 23, 24, 25, 26) else 17
        fixed[patch - 1] += fixed[reference - 1] / 2.0
    step = 1.651 / 30
    assert np.allclose(plain[1:], np.cumsum(a * step), rtol=1e-12)
    assert np.allclose(corrected[1:], np.cumsum(fixed * step), rtol=1e-12)


def test_reconstruction_options_are_checked() -> None:
    layout = PatchLayout.uniform(0.0, 1.0, 4, h_b=0.01)
    v = np.zeros((1, 4))
    with pytest.raises(ValidationError, match="modes: the modal method needs a ModeBasis"):
        reconstruct(v, layout, method=Method.MODAL)
    with pytest.raises(ValidationError, match="correction: the correction factor belongs"):
        reconstruct(v, layout, correction=ThesisCorrection())
    with pytest.raises(ValidationError, match=r"30-patch layout; this layout has 4 patches"):
        reconstruct(v, layout, method=Method.THESIS, correction=ThesisCorrection())
    with pytest.raises(
        ValidationError,
        match=r"correction: patch numbers must be 1 to 4 \(the layout.s patches\), got 5",
    ):
        reconstruct(v, layout, method=Method.THESIS, correction=ThesisCorrection(references={5: 1}))
    with pytest.raises(ValidationError, match=r"boundary: clamped-clamped needs at least 3"):
        reconstruct(
            v[:, :2], PatchLayout.uniform(0.0, 1.0, 2, h_b=0.01), boundary=Boundary.CLAMPED_CLAMPED
        )
    other = ModeBasis.uniform_beam(PatchLayout.uniform(0.0, 1.0, 6, h_b=0.01), 1, 3)
    with pytest.raises(ValidationError, match=r"modes: expected shapes at the 5 patch boundaries"):
        reconstruct(v, layout, method=Method.MODAL, modes=other)
    with pytest.raises(ValidationError, match=r"n_modes: expected 1 to 4"):
        ModeBasis.uniform_beam(layout, 1, 5)


def test_wing_patch_voltages_from_beam_and_plate_wings() -> None:
    """Voltages read from the FE aircraft equal the patch law on its slopes (beam), and a plate
    wing of the same section gives the same voltages to within its plate effects (nu = 0)."""
    import dataclasses

    import scipy.sparse
    import scipy.sparse.linalg

    from fusevib.io.aircraft_file import default_aircraft
    from fusevib.sensing.piezo import wing_patch_voltages
    from fusevib.structure.aircraft import SupportKind, WingStructure
    from fusevib.structure.fe.aircraft_model import build_aircraft
    from fusevib.structure.fe.wing_fields import WingQuantity, WingSide, wing_field

    base = default_aircraft()
    solid = dataclasses.replace(base.wing.solid, nu=0.0)
    layout = PatchLayout.uniform(0.0, base.wing.semi_span, 30, h_b=solid.thickness)
    tips = {}
    for structure in (WingStructure.BEAM, WingStructure.PLATE):
        wing = dataclasses.replace(base.wing, structure=structure, solid=solid)
        config = dataclasses.replace(
            base, wing=wing, supports=dataclasses.replace(base.supports, kind=SupportKind.FIXED)
        )
        aircraft = build_aircraft(config)
        model = aircraft.structural
        n = config.wing.n_elements
        force = np.zeros(model.n_dof)
        tip_nodes = (
            [f"R{n}"]
            if structure is WingStructure.BEAM
            else [f"R{n}c{j}" for j in range(config.wing.chordwise_elements + 1)]
        )
        for name in tip_nodes:
            force[model.dof_labels.index(f"{name}.uz")] = 1.0 / len(tip_nodes)
        x = scipy.sparse.linalg.spsolve(scipy.sparse.csc_array(model.K), force)
        voltages = wing_patch_voltages(aircraft, WingSide.RIGHT, layout) @ x
        if structure is WingStructure.BEAM:
            slopes = wing_field(aircraft, WingSide.RIGHT, layout.boundaries, WingQuantity.SLOPE) @ x
            assert np.allclose(voltages, patch_voltages(slopes[None, :], layout)[0], rtol=1e-12)
        tips[structure] = voltages
    beam, plate = tips[WingStructure.BEAM], tips[WingStructure.PLATE]
    # The plate's patches read the beam's voltages; near the tip, where the load is spread
    # over the chord and the curvature vanishes, the plate's own field departs a little.
    assert np.allclose(plate[:25], beam[:25], rtol=5e-3)
    assert np.allclose(plate, beam, rtol=2e-2)
