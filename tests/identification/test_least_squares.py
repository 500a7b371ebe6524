import numpy as np
import pytest

from fusevib.core.exceptions import ModelError
from fusevib.identification import least_squares
from fusevib.identification.least_squares import fit_b_d_x0

from .conftest import noisy, random_modal_system


@pytest.mark.parametrize("feedthrough", [False, True])
def test_noise_free_b_d_and_initial_states_are_recovered_exactly(
    feedthrough: bool, rng: np.random.Generator
) -> None:
    system = random_modal_system(3, 2, 3, rng)
    D = rng.standard_normal((3, 2)) if feedthrough else np.zeros((3, 2))
    records_u, records_y, starts = [], [], []
    for n_samples in (400, 700):  # two experiments, each with its own initial state
        u = rng.standard_normal((n_samples, 2))
        x0 = rng.standard_normal(6)
        y = system.simulate(u, x0) + u @ D.T
        records_u.append(u)
        records_y.append(y)
        starts.append(x0)
    B, D_hat, x0_hat = fit_b_d_x0(
        system.A,
        system.C,
        tuple(records_u),
        tuple(records_y),
        feedthrough=feedthrough,
        estimate_x0=True,
    )
    assert np.allclose(B, system.B, rtol=0, atol=1e-8 * np.abs(system.B).max())
    assert np.allclose(D_hat, D, rtol=0, atol=1e-8)
    for estimated, true in zip(x0_hat, starts, strict=True):
        assert np.allclose(estimated, true, rtol=0, atol=1e-8 * np.abs(true).max())


def test_real_poles_are_handled(rng: np.random.Generator) -> None:
    A = np.diag([0.5, -0.3, 0.8])
    B = rng.standard_normal((3, 1))
    C = rng.standard_normal((2, 3))
    u = rng.standard_normal((300, 1))
    x = np.zeros(3)
    y = np.empty((300, 2))
    for k in range(300):
        y[k] = C @ x
        x = A @ x + B @ u[k]
    B_hat, _, _ = fit_b_d_x0(A, C, (u,), (y,), feedthrough=False, estimate_x0=False)
    assert np.allclose(B_hat, B, atol=1e-10)


def test_repeated_poles_are_refused(rng: np.random.Generator) -> None:
    A = np.array([[0.9, 1.0], [0.0, 0.9]])
    u = rng.standard_normal((50, 1))
    with pytest.raises(ModelError, match="repeated poles"):
        fit_b_d_x0(A, np.eye(2), (u,), (u @ np.ones((1, 2)),), feedthrough=False, estimate_x0=False)


def test_a_long_record_filtered_in_chunks_gives_the_same_estimate(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The normal equations accumulated chunk by chunk (the filter state carried across) equal
    # those of the whole record: the estimates agree to rounding.
    rng = np.random.default_rng(7)
    system = random_modal_system(3, 2, 2, rng)
    u = rng.standard_normal((20000, 2))
    y = noisy(system.simulate(u, x0=rng.standard_normal(6)), 40, rng)
    A, C = system.A, system.C
    whole = fit_b_d_x0(A, C, (u,), (y,), feedthrough=True, estimate_x0=True)
    monkeypatch.setattr(least_squares, "MIN_CHUNK_SAMPLES", 1000)
    monkeypatch.setattr(least_squares, "CHUNK_BYTES", 8 * 6 * 3 * 1000)  # 1000-sample chunks
    chunked = fit_b_d_x0(A, C, (u,), (y,), feedthrough=True, estimate_x0=True)
    for a, b in zip(whole[:2], chunked[:2], strict=True):
        assert np.max(np.abs(a - b)) < 1e-10 * np.max(np.abs(a))
    assert np.max(np.abs(whole[2][0] - chunked[2][0])) < 1e-10 * np.max(np.abs(whole[2][0]))


def test_the_free_response_is_each_pole_s_powers() -> None:
    # A complex pair, a real pole, a pole at zero (a delay) and a negative one; from k = 3.
    turn = 0.9 * np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]])
    A = np.zeros((5, 5))
    A[:2, :2], A[2, 2], A[4, 4] = turn, 0.5, -0.7
    filters = least_squares.ModalFilters.from_matrices(A, np.ones((2, 5)))
    k = np.arange(3, 10)
    powers = filters.poles.astype(complex)[:, None] ** k[None, :]  # by repeated products
    expected = np.where(filters.imaginary[:, None], powers.imag, powers.real)
    assert np.allclose(filters.free_response(7, offset=3), expected, rtol=0, atol=1e-15)
    # From k = 0 the pole at zero is an impulse.
    assert np.array_equal(filters.free_response(3)[filters.poles == 0], [[1.0, 0.0, 0.0]])
