"""Chapter 2's identification section against the closed-form physics of the 3-DOF chain."""

from pathlib import Path

import numpy as np
import pytest

from fusevib.analysis.superposition import closed_form_response
from fusevib.core.exceptions import ValidationError
from fusevib.identification.estimator import SubspaceID
from fusevib.presets import thesis_3dof
from fusevib.report import thesis_values as thesis
from fusevib.report.chapter2_identification import (
    FRF_MODEL_TOLERANCE,
    ROUNDING_TOLERANCE,
    eq_2_31_note,
    frf_model_row_note,
    identification_section,
    percent_text,
)
from fusevib.report.chapter_result import comparison_row

from ..conftest import symmetric_3dof_eigenvalues


@pytest.fixture(scope="module")
def section(tmp_path_factory: pytest.TempPathFactory) -> tuple[object, ...]:
    folder = tmp_path_factory.mktemp("ch2id")
    parts = identification_section(
        thesis_3dof(), folder, dt=1e-3, quick=True, row=comparison_row, progress=lambda _: None
    )
    return (*parts, folder)


def test_wing_to_fuselage_model_is_the_fuselage_equation(section: tuple[object, ...]) -> None:
    _, figures, metrics, _, folder = section
    assert metrics["order"] == 2  # type: ignore[index]
    # |s| = sqrt(k22 / m2) = sqrt(2 * 10002 / 10) rad/s (thesis Table 1).
    assert metrics["natural_frequency_rad_s"] == pytest.approx(np.sqrt(20004 / 10), rel=1e-6)  # type: ignore[index]
    assert min(metrics["validation_fit_percent"].values()) > 99.9  # type: ignore[index]
    expected_hz = np.sqrt(symmetric_3dof_eigenvalues()) / (2 * np.pi)
    assert np.allclose(metrics["frf_model_natural_frequencies_hz"], expected_hz, rtol=1e-9)  # type: ignore[index]
    assert (Path(folder) / "ch2_identified_step.csv").exists()  # type: ignore[arg-type]
    assert figures[0][0] == "ch2_identified_step.png"  # type: ignore[index]


def test_rows_quote_the_printed_thesis_models(section: tuple[object, ...]) -> None:
    rows = {r["quantity"]: r for r in section[0]}  # type: ignore[attr-defined]
    sine_model = np.linalg.eigvals(np.array(thesis.EQ_2_28_A_SINE_MODEL))
    row = rows["wing -> fuselage model: natural frequency (Eq. 2.28, sine record)"]
    assert row["thesis"] == pytest.approx(np.abs(sine_model[0]), rel=1e-12)
    assert row["unit"] == "rad/s"


@pytest.mark.parametrize("load", ["step", "sine"])
def test_a_single_thesis_record_cannot_identify_a_two_input_model(load: str) -> None:
    # Both wing displacements are combinations of the same three modes: not persistently exciting.
    preset = thesis_3dof()
    t = np.arange(0.0, 5.0, 5e-4)
    record = closed_form_response(preset.model, preset.load(load), t)
    with pytest.raises(ValidationError, match="not persistently exciting"):
        SubspaceID(order=2, horizon=3, feedthrough=True).fit(
            record.select(["x1", "x3"]).values, record.select(["x2"]).values, dt=5e-4
        )


def test_notes_quote_the_computed_frequencies(section: tuple[object, ...]) -> None:
    rows, _, metrics, notes, _ = section
    model_hz = np.sqrt(symmetric_3dof_eigenvalues()) / (2 * np.pi)
    poles = np.linalg.eigvals(np.array(thesis.EQ_2_31_A_FRF_MODEL))
    printed_hz = np.sort(np.abs(poles[poles.imag > 0])) / (2 * np.pi)
    below = 1.0 - printed_hz / model_hz
    assert np.all(below > ROUNDING_TOLERANCE)  # the thesis's FRF model is low on every mode
    assert notes[-1] == (  # type: ignore[index]
        "The thesis's FRF model (Eq. 2.31) puts the modes at "
        + ", ".join(f"{f:.3f}" for f in printed_hz)
        + f" Hz, {percent_text(below)} below the model's own "
        + ", ".join(f"{f:.3f}" for f in model_hz)
        + " Hz."
    )
    order_row = rows[0]  # type: ignore[index]
    assert order_row["thesis"] == len(thesis.EQ_2_27_A_STEP_MODEL)
    assert order_row["note"].endswith(f"automatic order is {metrics['order']}, the same")  # type: ignore[index]
    frf_rows = [r for r in rows if r["quantity"].startswith("FRF model")]  # type: ignore[attr-defined]
    assert all(r["note"].endswith("equals the modal analysis to 1e-9") for r in frf_rows)


def test_eq_2_31_note_wording_follows_the_signs_and_the_tolerance() -> None:
    model = np.array([5.0, 18.0, 19.0])
    assert " 2.0-4.0 % above " in eq_2_31_note(model * np.array([1.02, 1.03, 1.04]), model)
    assert " 0.0-2.0 % off " in eq_2_31_note(model * np.array([0.99, 1.02, 1.0]), model)
    assert " agreeing to rounding with " in eq_2_31_note(
        model * (1 + 0.5 * ROUNDING_TOLERANCE), model
    )


def test_frf_row_note_says_equal_only_within_its_tolerance() -> None:
    assert frf_model_row_note(5.0 * (1 + 0.5 * FRF_MODEL_TOLERANCE), 5.0).endswith(
        "equals the modal analysis to 1e-9"
    )
    assert frf_model_row_note(5.0 * (1 + 1e-6), 5.0).endswith(
        "differs from the modal analysis's 5.000 Hz by 1.0e-06"
    )
