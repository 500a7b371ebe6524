import numpy as np
import pytest
import scipy.signal

from fusevib.analysis.state_space import structural_state_space
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.conversion import ContinuousMethod, modal_parameters, to_continuous
from fusevib.presets import thesis_3dof

from ..conftest import symmetric_3dof_eigenvalues


@pytest.fixture
def continuous() -> StateSpaceModel:
    return structural_state_space(thesis_3dof().model, ["x1", "x3"])


@pytest.mark.parametrize(
    ("method", "scipy_name"), [(ContinuousMethod.ZOH, "zoh"), (ContinuousMethod.TUSTIN, "bilinear")]
)
def test_to_continuous_inverts_scipy_sampling(
    continuous: StateSpaceModel, method: ContinuousMethod, scipy_name: str
) -> None:
    A, B, C, D, _ = scipy.signal.cont2discrete(
        (continuous.A, continuous.B, continuous.C, continuous.D), 1e-3, scipy_name
    )
    back = to_continuous(StateSpaceModel(A, B, C, D, dt=1e-3), method)
    assert back.dt is None
    # Compare transfer functions (Tustin changes the state coordinates' scaling of B, C, D).
    s = 1j * 2 * np.pi * np.array([1.0, 5.5, 19.0])
    for point in s:
        expected = continuous.C @ np.linalg.solve(point * np.eye(6) - continuous.A, continuous.B)
        got = back.C @ np.linalg.solve(point * np.eye(6) - back.A, back.B) + back.D
        assert np.allclose(got, expected, rtol=1e-8, atol=1e-8 * np.abs(expected).max())


def test_modal_parameters_of_the_3dof_chain(continuous: StateSpaceModel) -> None:
    expected_hz = np.sqrt(symmetric_3dof_eigenvalues()) / (2 * np.pi)
    for model in (
        continuous,
        StateSpaceModel(
            *scipy.signal.cont2discrete(
                (continuous.A, continuous.B, continuous.C, continuous.D), 1e-3, "zoh"
            )[:4],
            dt=1e-3,
        ),
    ):
        modes = modal_parameters(model)
        assert np.allclose(modes.natural_frequencies_hz, expected_hz, rtol=1e-10)
        assert np.allclose(modes.damping_ratios, 0.05, atol=1e-10)


def test_conversion_errors(continuous: StateSpaceModel) -> None:
    with pytest.raises(ValidationError, match="expected a discrete-time model"):
        to_continuous(continuous)
    negative = StateSpaceModel(
        np.array([[-0.5]]), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)), dt=1.0
    )
    with pytest.raises(ModelError, match="negative real axis"):
        to_continuous(negative)
