"""The least-squares initial state and the blocked free response ``C A^k`` it is built on."""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.initial_state import (
    FREE_BLOCK,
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
