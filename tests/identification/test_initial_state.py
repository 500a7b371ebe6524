"""The least-squares initial state and the blocked free response ``C A^k`` it is built on."""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.initial_state import (
    FREE_BLOCK,
    NEGLIGIBLE,
    decay_samples,
    estimate_initial_state,
    fit_initial_state,
    free_response,
)
from fusevib.identification.simulation import discrete_response


def _by_recursion(A: np.ndarray, C: np.ndarray, n_samples: int) -> np.ndarray:
    out = np.empty((n_samples, C.shape[0], A.shape[0]))
    row = C.copy()
    for k in range(n_samples):
        out[k] = row
        row = row @ A
    return out


def _stable(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((6, 6))
    A *= 0.999 / max(abs(np.linalg.eigvals(A)))
    return A, rng.standard_normal((3, 6))


@pytest.mark.parametrize(
    "A",
    [
        _stable()[0],
        # a lightly damped rotation on the unit circle's edge, and a double integrator (a
        # defective pole at 1: the response grows linearly)
        np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]]),
        np.array([[1.0, 1.0], [0.0, 1.0]]),
    ],
)
def test_the_blocked_free_response_is_the_recursion(A: np.ndarray) -> None:
    C = np.random.default_rng(3).standard_normal((2, A.shape[0]))
    n_samples = 2 * FREE_BLOCK + 37  # two whole blocks and a part
    ours = free_response(A, C, n_samples)
    reference = _by_recursion(A, C, n_samples)
    scale = np.max(np.abs(reference), axis=(1, 2))[:, None, None]
    assert np.all(np.abs(ours - reference) <= 1e-9 * scale)


def test_a_noiseless_record_gives_back_its_initial_state() -> None:
    A, C = _stable(1)
    rng = np.random.default_rng(2)
    B, D = rng.standard_normal((6, 2)), rng.standard_normal((3, 2))
    model = StateSpaceModel(A, B, C, D, dt=1.0)
    u = rng.standard_normal((3000, 2))
    x0 = rng.standard_normal(6)
    y, _ = discrete_response(model, u, x0)
    found, y_hat = fit_initial_state(model, u, y)
    np.testing.assert_allclose(found, x0, rtol=0, atol=1e-9 * np.abs(x0).max())
    np.testing.assert_allclose(y_hat, y, rtol=0, atol=1e-9 * np.abs(y).max())
    np.testing.assert_array_equal(estimate_initial_state(model, u, y), found)


def test_a_long_stable_record_fits_x0_on_the_samples_its_free_response_lasts() -> None:
    # A non-normal A (eigenvector condition number about 1e3): ||C A^k|| falls to 1e-18 of
    # ||C|| within a few hundred samples of a 20,000-sample record; the rows after it must
    # not change x0 or the fitted output.
    rng = np.random.default_rng(4)
    A = np.array([[0.9, 50.0], [0.0, 0.8]])
    C = rng.standard_normal((2, 2))
    model = StateSpaceModel(A, rng.standard_normal((2, 1)), C, np.zeros((2, 1)), dt=1.0)
    u = rng.standard_normal((20_000, 1))
    x0 = np.array([3.0, -2.0])
    y = discrete_response(model, u, x0)[0] + 0.1 * rng.standard_normal((20_000, 2))
    free = _by_recursion(A, C, u.shape[0])  # the free response by the recursion
    norms = np.linalg.norm(free, axis=(1, 2))
    below = int(np.argmax(norms < NEGLIGIBLE * norms[0]))  # first sample under 1e-18
    kept = decay_samples(A, u.shape[0])
    assert below <= kept < 1000
    # The full least squares over every sample.
    y_zero = discrete_response(model, u)[0]
    x0_all = np.linalg.lstsq(free.reshape(-1, 2), (y - y_zero).ravel(), rcond=None)[0]
    found, y_hat = fit_initial_state(model, u, y)
    np.testing.assert_allclose(found, x0_all, rtol=1e-12)
    np.testing.assert_allclose(y_hat, y_zero + free @ x0_all, rtol=0, atol=1e-12)
    assert decay_samples(A, 0) == 0


@pytest.mark.parametrize(
    "A",
    [
        np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]]),  # on the circle
        np.array([[1.0, 1.0], [0.0, 1.0]]),  # defective: no modal bound
        np.array([[1.01]]),  # unstable
    ],
)
def test_a_response_that_does_not_decay_keeps_every_sample(A: np.ndarray) -> None:
    assert decay_samples(A, 5000) == 5000
