import numpy as np
import pytest

from fusevib.analysis.frequency import frf_state_space
from fusevib.analysis.state_space import structural_state_space
from fusevib.core.exceptions import ValidationError
from fusevib.identification.conversion import modal_parameters
from fusevib.identification.frequency import identify_frf
from fusevib.presets import thesis_3dof

from ..conftest import symmetric_3dof_eigenvalues


@pytest.fixture
def frf_3dof() -> object:
    model = structural_state_space(thesis_3dof().model, ["x1", "x3"])
    return frf_state_space(model, np.linspace(0.0, 40.0, 401))


def test_continuous_model_from_the_thesis_frf_recovers_all_three_modes(frf_3dof: object) -> None:
    result = identify_frf(frf_3dof)  # type: ignore[arg-type]
    assert result.order == 6
    modes = modal_parameters(result.model)
    expected_hz = np.sqrt(symmetric_3dof_eigenvalues()) / (2 * np.pi)
    assert np.allclose(modes.natural_frequencies_hz, expected_hz, rtol=1e-9)
    assert np.allclose(modes.damping_ratios, 0.05, atol=1e-9)
    H = frf_state_space(result.model, frf_3dof.frequencies_hz).H  # type: ignore[attr-defined]
    assert np.max(np.abs(H - frf_3dof.H)) < 1e-9 * np.max(np.abs(frf_3dof.H))  # type: ignore[attr-defined]
    assert result.model.input_names == ("F_x1", "F_x3")


def test_discrete_model_from_frf(frf_3dof: object) -> None:
    result = identify_frf(frf_3dof, 6, dt=1e-3)  # type: ignore[arg-type]
    assert result.model.dt == 1e-3
    modes = modal_parameters(result.model)
    expected_hz = np.sqrt(symmetric_3dof_eigenvalues()) / (2 * np.pi)
    # A discrete model cannot match a continuous FRF exactly; at 1 kHz it is close.
    assert np.allclose(modes.natural_frequencies_hz, expected_hz, rtol=1e-3)


def test_frf_errors(frf_3dof: object) -> None:
    with pytest.raises(ValidationError, match=r"below the Nyquist 5\.0 Hz"):
        identify_frf(frf_3dof, 6, dt=0.1)  # type: ignore[arg-type]
    with pytest.raises(ValidationError, match="horizon: expected horizon"):
        identify_frf(frf_3dof, 6, horizon=2)  # type: ignore[arg-type]
