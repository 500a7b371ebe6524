"""Wing fields at any span station against the closed-form static cantilever.

A cantilever under a tip force P has w(s) = P s^2 (3L - s) / (6 EI), w'(s) = P s (2L - s) /
(2 EI) and w''(s) = P (L - s) / EI (Euler-Bernoulli); the Timoshenko beam adds the shear
deflection P s / (kappa G A), and its nodal rotations are the bending slopes above.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.aircraft import SupportKind
from fusevib.structure.fe.aircraft_model import build_aircraft
from fusevib.structure.fe.beams import SHEAR_FACTOR, SHEAR_NU
from fusevib.structure.fe.wing_fields import WingQuantity, WingSide, surface_strain, wing_field


@pytest.fixture(scope="module")
def cantilever() -> tuple[object, np.ndarray]:
    base = default_aircraft()
    config = dataclasses.replace(
        base, supports=dataclasses.replace(base.supports, kind=SupportKind.FIXED)
    )
    aircraft = build_aircraft(config)
    labels = aircraft.structural.dof_labels
    n = config.wing.n_elements
    force = np.zeros(len(labels))
    force[labels.index(f"R{n}.uz")] = 1.0  # 1 N up at the right tip
    force[labels.index(f"L{n}.uz")] = 1.0
    x = scipy.sparse.linalg.spsolve(aircraft.structural.K.tocsc(), force)
    return aircraft, x


STATIONS = np.array([0.0, 0.1, 0.4321, 0.8, 1.2345, 1.651])


@pytest.mark.parametrize("side", list(WingSide))
def test_fields_match_the_static_cantilever(
    cantilever: tuple[object, np.ndarray], side: WingSide
) -> None:
    aircraft, x = cantilever
    s = aircraft.config.wing.section  # type: ignore[attr-defined]
    L = aircraft.config.wing.semi_span  # type: ignore[attr-defined]
    EI = s.EI_flap
    w = wing_field(aircraft, side, STATIONS) @ x  # type: ignore[arg-type]
    slope = wing_field(aircraft, side, STATIONS, WingQuantity.SLOPE) @ x  # type: ignore[arg-type]
    kappa = wing_field(aircraft, side, STATIONS, WingQuantity.CURVATURE) @ x  # type: ignore[arg-type]
    # Timoshenko cantilever: bending plus shear deflection, kappa G A = (5/6) EA / (2 (1 + 0.3)).
    kGA = SHEAR_FACTOR * s.EA / (2 * (1 + SHEAR_NU))
    exact_w = STATIONS**2 * (3 * L - STATIONS) / (6 * EI) + STATIONS / kGA
    # Exact at the nodes; between them the cubic reads the shear-inclusive nodal values, an
    # error below a tenth of the shear deflection there (7e-5 of w at s = 0.1 m).
    nodes = np.isin(STATIONS, aircraft.wing_stations_m)  # type: ignore[attr-defined]
    assert np.allclose(w[nodes], exact_w[nodes], rtol=1e-9, atol=1e-15)
    assert np.allclose(w, exact_w, rtol=1e-4, atol=1e-15)
    # Slope: exact at the nodes; between them the interpolant's slope carries part of the shear
    # angle gamma = P / (kappa G A), no more than 1.5 gamma (a cubic's slope overshoots by 3/2).
    gamma = 1.0 / kGA
    exact_slope = STATIONS * (2 * L - STATIONS) / (2 * EI)
    assert np.allclose(slope[nodes], exact_slope[nodes], rtol=1e-9, atol=1e-15)
    assert np.all(np.abs(slope - exact_slope) <= 1.5 * gamma)
    # Curvature from the element-average rotation changes: exact for a linear moment.
    assert np.allclose(kappa, (L - STATIONS) / EI, rtol=1e-9, atol=1e-12)
    strain = surface_strain(aircraft, side, STATIONS, 0.01) @ x  # type: ignore[arg-type]
    assert np.allclose(strain, -0.01 * kappa, rtol=1e-12)


def test_root_follows_the_fuselage() -> None:
    aircraft = build_aircraft(default_aircraft())  # elastic supports: the fuselage moves
    labels = aircraft.structural.dof_labels
    roll = np.zeros(len(labels))
    roll[labels.index("F.rx")] = 1e-3  # a small rigid roll of the fuselage alone
    half = 0.5 * aircraft.config.fuselage.width
    right = wing_field(aircraft, WingSide.RIGHT, [0.0]) @ roll
    left = wing_field(aircraft, WingSide.LEFT, [0.0]) @ roll
    assert right[0] == pytest.approx(1e-3 * half)
    assert left[0] == pytest.approx(-1e-3 * half)


def test_stations_off_the_wing_are_refused(cantilever: tuple[object, np.ndarray]) -> None:
    aircraft, _ = cantilever
    with pytest.raises(ValidationError, match=r"stations_m: expected distances from the root"):
        wing_field(aircraft, WingSide.RIGHT, [0.5, 2.0])  # type: ignore[arg-type]


def test_curvature_under_a_distributed_load_converges_at_second_order() -> None:
    """Uniform load q on a cantilever: w'' = q (L - s)^2 / (2 EI), quadratic in s."""
    errors = []
    for n in (10, 20, 40):
        base = default_aircraft()
        config = dataclasses.replace(
            base,
            wing=dataclasses.replace(base.wing, n_elements=n),
            supports=dataclasses.replace(base.supports, kind=SupportKind.FIXED),
        )
        aircraft = build_aircraft(config)
        labels = aircraft.structural.dof_labels
        # Consistent nodal loads of q = 1 N/m on each element: q L_e / 2 at its two nodes,
        # and the end moments +-q L_e^2 / 12 (about x, sign for the right wing's span).
        L, le = config.wing.semi_span, config.wing.semi_span / n
        force = np.zeros(len(labels))
        for k in range(1, n + 1):
            force[labels.index(f"R{k}.uz")] = le if k < n else le / 2
        force[labels.index(f"R{n}.rx")] = -(le**2) / 12
        x = scipy.sparse.linalg.spsolve(aircraft.structural.K.tocsc(), force)
        kappa = wing_field(aircraft, WingSide.RIGHT, STATIONS, WingQuantity.CURVATURE) @ x
        exact = (L - STATIONS) ** 2 / (2 * config.wing.section.EI_flap)
        errors.append(np.max(np.abs(kappa - exact)) / exact.max())
    assert errors[-1] < 1e-3
    assert errors[0] / errors[1] > 3.5
    assert errors[1] / errors[2] > 3.5


def test_modal_model_outputs_wing_curvature(cantilever: tuple[object, np.ndarray]) -> None:
    """With every mode kept, the modal model's static gain to a curvature reading is the static
    solution's curvature."""
    from fusevib.analysis.modal import modal_analysis
    from fusevib.analysis.modal_reduction import modal_state_space

    aircraft, x = cantilever
    model = aircraft.structural  # type: ignore[attr-defined]
    n = aircraft.config.wing.n_elements  # type: ignore[attr-defined]
    reading = wing_field(aircraft, WingSide.RIGHT, [0.3], WingQuantity.CURVATURE)  # type: ignore[arg-type]
    system = modal_state_space(
        model,
        modal_analysis(model),
        [f"R{n}.uz", f"L{n}.uz"],
        ["R1.uz"],
        output_vectors=reading,
        output_names=["kappa_R_0.3"],
        output_units=["1/m"],
    )
    gain = -system.C @ np.linalg.solve(system.A, system.B)  # static gain, (2 outputs, 2 inputs)
    assert system.output_names == ("R1.uz", "kappa_R_0.3")
    assert gain[1].sum() == pytest.approx(float((reading @ x)[0]), rel=1e-8)
