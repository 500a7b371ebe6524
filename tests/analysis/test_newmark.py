"""Newmark's direct integration of the full FE aircraft against its modal superposition.

The truth for both is the same equation of motion: the default aircraft on its elastic
supports with 5 % damping on every mode, ``C = M X diag(2 zeta omega) X^T M`` over all modes
(exactly what the modal model assumes). With every mode kept, the modal state space
discretised exactly (zero-order hold, exact for a step) is the exact solution; Newmark's
average-acceleration rule converges to it at second order in ``dt``.
"""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.modal_reduction import modal_state_space
from fusevib.analysis.newmark import newmark
from fusevib.analysis.transient import Hold, discretize
from fusevib.core.exceptions import ValidationError
from fusevib.core.fuselage import FUSELAGE_FE_LABELS
from fusevib.identification.simulation import discrete_response
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.fe.aircraft_model import (
    build_aircraft,
    vertical_force_loads,
)

DURATION_S = 0.5


@pytest.fixture(scope="module")
def aircraft_case() -> dict[str, object]:
    aircraft = build_aircraft(default_aircraft())
    model = aircraft.structural
    modes = modal_analysis(model)  # every mode: dense eigen-solve
    X, omega = modes.mode_shapes, modes.natural_frequencies_rad_s
    MX = model.M @ X
    C = MX @ np.diag(2 * 0.05 * omega) @ MX.T
    loads, _ = vertical_force_loads(aircraft, (6, 12, 18, 24, 30), 0.1625)
    outputs = [*FUSELAGE_FE_LABELS, "R30.uz", "L30.uz"]
    rows = [model.dof_labels.index(d) for d in outputs]
    return {"aircraft": aircraft, "modes": modes, "C": C, "loads": loads, "rows": rows}


def _modal_step(case: dict[str, object], n_modes: int, dt: float) -> np.ndarray:
    aircraft = case["aircraft"]
    model = aircraft.structural  # type: ignore[attr-defined]
    full = case["modes"]
    modes = modal_analysis(model, n_modes=n_modes) if n_modes < model.n_dof else full
    labels = [model.dof_labels[r] for r in case["rows"]]  # type: ignore[attr-defined]
    system = modal_state_space(model, modes, [], labels, load_vectors=case["loads"])  # type: ignore[arg-type]
    n = round(DURATION_S / dt) + 1
    u = np.tile([-10.0] * 5 + [-20.0] * 5, (n, 1))
    return discrete_response(discretize(system, dt, Hold.ZOH), u)[0]


def _newmark_step(case: dict[str, object], dt: float) -> np.ndarray:
    model = case["aircraft"].structural  # type: ignore[attr-defined]
    n = round(DURATION_S / dt) + 1
    u = np.tile([-10.0] * 5 + [-20.0] * 5, (n, 1))
    x = newmark(model.M, case["C"], model.K, case["loads"], u, dt)  # type: ignore[arg-type]
    return x[:, case["rows"]]  # type: ignore[index]


def test_newmark_converges_to_the_exact_modal_solution_at_second_order(
    aircraft_case: dict[str, object],
) -> None:
    n_dof = aircraft_case["aircraft"].structural.n_dof  # type: ignore[attr-defined]
    errors = []
    for dt in (1e-3, 5e-4):
        exact = _modal_step(aircraft_case, n_dof, dt)
        direct = _newmark_step(aircraft_case, dt)
        # Relative to each output's peak; fuselage heave, roll, pitch and the two wing tips.
        peak = np.max(np.abs(exact), axis=0)
        # x, y and yaw stay zero under vertical forces on a symmetric aircraft (round-off only).
        excited = peak > 1e-6 * peak.max()
        errors.append(np.max(np.abs(direct - exact)[:, excited] / peak[excited]))
    assert errors[0] < 5e-3
    # Halving dt divides the error by four (second order), give or take.
    assert 3.0 < errors[0] / errors[1] < 5.0


def test_forty_modes_match_the_full_model_on_the_fuselage(aircraft_case: dict[str, object]) -> None:
    dt = 2.5e-4
    truncated = _modal_step(aircraft_case, 40, dt)
    direct = _newmark_step(aircraft_case, dt)
    fuselage = [FUSELAGE_FE_LABELS.index(d) for d in ("F.uz", "F.rx", "F.ry")]
    peak = np.max(np.abs(direct[:, fuselage]), axis=0)
    error = np.max(np.abs(truncated[:, fuselage] - direct[:, fuselage]), axis=0) / peak
    assert np.all(error < 1e-2)


def test_newmark_checks_its_load_vectors() -> None:
    M = np.eye(2)
    with pytest.raises(ValidationError, match=r"load_vectors: expected shape \(2, n_inputs\)"):
        newmark(M, 0 * M, M, np.ones((3, 1)), np.ones((4, 1)), 0.1)


def test_rayleigh_damped_aircraft_model_matches_newmark_with_alpha_m_plus_beta_k() -> None:
    """Rayleigh damping from the TOML: the modal model (every mode) and Newmark on
    C = alpha M + beta K solve the same equations."""
    from fusevib.analysis.aircraft_response import (
        AircraftLoadCase,
        aircraft_state_space,
        case_forces,
    )
    from fusevib.io.aircraft_file import DEFAULT_TOML, parse_aircraft

    text = DEFAULT_TOML.replace(
        "modal_ratio = 0.05 ", "rayleigh_alpha = 0.8\nrayleigh_beta = 2.0e-4\n# "
    )
    config = parse_aircraft(text)
    assert config.rayleigh == (0.8, 2.0e-4)
    aircraft = build_aircraft(config)
    model = aircraft.structural
    system = aircraft_state_space(aircraft, n_modes=model.n_dof)
    dt = 5e-4
    t = np.arange(0.0, DURATION_S + dt / 2, dt)
    u = case_forces(AircraftLoadCase.VALIDATION_STEP, t)
    modal = discrete_response(discretize(system, dt, Hold.ZOH), u)[0]
    loads, _ = vertical_force_loads(aircraft, (6, 12, 18, 24, 30), 0.25 * config.wing.chord)
    C = 0.8 * model.M + 2.0e-4 * model.K
    x = newmark(model.M, C, model.K, loads, u, dt)
    rows = [model.dof_labels.index(name) for name in system.output_names]
    direct = x[:, rows]
    peak = np.max(np.abs(modal), axis=0)
    moved = peak > 1e-6 * peak.max()
    error = np.max(np.abs(direct - modal)[:, moved], axis=0) / peak[moved]
    assert np.all(error < 2e-3)
