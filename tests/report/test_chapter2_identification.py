"""Chapter 2's identification section against the closed-form physics of the 3-DOF chain."""

from pathlib import Path

import numpy as np
import pytest

from fusevib.analysis.superposition import closed_form_response
from fusevib.core.exceptions import ValidationError
from fusevib.identification.estimator import SubspaceID
from fusevib.presets import thesis_3dof
from fusevib.report import thesis_values as thesis
from fusevib.report.chapter2_identification import identification_section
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
