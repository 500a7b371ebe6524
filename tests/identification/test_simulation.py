import numpy as np
import pytest
import scipy.signal

from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.simulation import discrete_response, predict_model, propagate

from .conftest import random_modal_system


def _model(rng: np.random.Generator, with_k: bool = True) -> StateSpaceModel:
    system = random_modal_system(3, 2, 2, rng)
    K = 0.01 * rng.standard_normal((6, 2)) if with_k else None
    return StateSpaceModel(system.A, system.B, system.C, rng.standard_normal((2, 2)), K=K, dt=0.5)


def test_simulation_matches_scipy_dlsim(rng: np.random.Generator) -> None:
    model = _model(rng)
    u = rng.standard_normal((3000, 2))
    x0 = rng.standard_normal(6)
    y, x = discrete_response(model, u, x0)
    _, y_ref, x_ref = scipy.signal.dlsim((model.A, model.B, model.C, model.D, 0.5), u, x0=x0)
    assert np.allclose(y, y_ref, rtol=0, atol=1e-11 * np.abs(y_ref).max())
    assert np.allclose(x, x_ref, rtol=0, atol=1e-11 * np.abs(x_ref).max())


def test_defective_state_matrix_falls_back_to_the_loop() -> None:
    # A Jordan block: repeated pole 0.9, one eigenvector; x[k] = [0.9^k + k 0.9^(k-1), 0.9^k].
    A = np.array([[0.9, 1.0], [0.0, 0.9]])
    states = propagate(A, np.zeros((30, 2)), np.array([1.0, 1.0]))
    k = np.arange(30)
    assert np.allclose(states[:, 0], 0.9**k + k * 0.9 ** np.maximum(k - 1, 0), rtol=1e-12)
    assert np.allclose(states[:, 1], 0.9**k, rtol=1e-12)


def _reference_prediction(
    model: StateSpaceModel, u: np.ndarray, y: np.ndarray, steps: int
) -> np.ndarray:
    """Textbook k-step predictor, one sample at a time (independent of fusevib's vectorised one)."""
    A, B, C, D, K = model.A, model.B, model.C, model.D, model.K
    assert K is not None
    N, n = u.shape[0], model.n_states
    x_filter = np.zeros((N + 1, n))  # x(t | t-1)
    for t in range(N):
        e = y[t] - C @ x_filter[t] - D @ u[t]
        x_filter[t + 1] = A @ x_filter[t] + B @ u[t] + K @ e
    y_hat = np.empty_like(y)
    for t in range(N):
        start = max(t - steps + 1, 0)
        x = x_filter[start].copy() if t - steps + 1 >= 0 else np.zeros(n)
        if t - steps + 1 < 0:  # no measured output old enough: pure simulation from 0
            for j in range(t):
                x = A @ x + B @ u[j]
        else:
            for j in range(start, t):
                x = A @ x + B @ u[j]
        y_hat[t] = C @ x + D @ u[t]
    return y_hat


@pytest.mark.parametrize("steps", [1, 4])
def test_k_step_prediction_matches_the_textbook_recursion(
    steps: int, rng: np.random.Generator
) -> None:
    model = _model(rng)
    u = rng.standard_normal((300, 2))
    y = rng.standard_normal((300, 2))
    assert model.K is not None
    assert np.max(np.abs(np.linalg.eigvals(model.A - model.K @ model.C))) < 1.0
    expected = _reference_prediction(model, u, y, steps)
    scale = np.abs(expected).max()
    assert np.allclose(predict_model(model, u, y, steps), expected, rtol=0, atol=1e-11 * scale)


def test_prediction_without_k_is_simulation(rng: np.random.Generator) -> None:
    model = _model(rng, with_k=False)
    u = rng.standard_normal((200, 2))
    y_sim, _ = discrete_response(model, u)
    assert np.array_equal(predict_model(model, u, rng.standard_normal((200, 2)), 3), y_sim)


def test_errors_name_the_argument(rng: np.random.Generator) -> None:
    model = _model(rng)
    u = rng.standard_normal((50, 2))
    with pytest.raises(ValidationError, match="steps: expected an integer >= 1, got 0"):
        predict_model(model, u, u, 0)
    with pytest.raises(ValidationError, match=r"u: expected 2 channels .* \(is it transposed"):
        discrete_response(model, u.T)
    with pytest.raises(ValidationError, match="y: expected 50 samples like u, got 49"):
        predict_model(model, u, u[:49], 1)
    with pytest.raises(ValidationError, match="expected a discrete-time model"):
        discrete_response(model.replace(dt=None), u)
