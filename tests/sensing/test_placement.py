"""Sensor placement on cases whose best choice is known by construction or by exhaustion."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.sensing.placement import (
    Placement,
    PlacementMethod,
    greedy_placement,
    held_out_fit,
    qr_placement,
    uniform_layout,
)


def test_qr_takes_the_strong_orthogonal_rows_in_order_of_their_norm() -> None:
    """Rows 2, 5, 7 are 10 e0, 9 e1, 8 e2 (orthogonal); the other five are 0.1 or smaller.
    Pivoted QR takes the largest remaining part first: 2, 5, 7, with |R_jj| = 10, 9, 8."""
    rng = np.random.default_rng(1)
    S = 0.05 * rng.uniform(-1.0, 1.0, (8, 3))
    S[2], S[5], S[7] = [10.0, 0.0, 0.0], [0.0, 9.0, 0.0], [0.0, 0.0, 8.0]
    names = [f"V_R{i + 1}" for i in range(8)]
    placement = qr_placement(S, 3, names=names)
    assert isinstance(placement, Placement)
    assert placement.method is PlacementMethod.QR
    assert placement.indices == (2, 5, 7)
    assert placement.names == ("V_R3", "V_R6", "V_R8")
    assert placement.criterion == pytest.approx((10.0, 9.0, 8.0), rel=1e-15)
    with pytest.raises(AttributeError):
        placement.indices = (0,)  # type: ignore[misc]


def test_qr_pair_is_the_exhaustive_best_pair_of_orthogonal_columns() -> None:
    """Eight rows, each along one of two orthogonal directions with distinct norms: the
    area |det| of a pair is the product of norms along different directions, so the best
    pair is the longest row of each direction, which pivoted QR takes (k = 2 of 8)."""
    norms = np.array([3.0, 1.0, 4.0, 1.5, 5.0, 9.0, 2.0, 6.0])
    directions = np.array([0, 1, 0, 1, 0, 1, 0, 1])
    S = np.zeros((8, 2))
    S[np.arange(8), directions] = norms
    best = max(
        itertools.combinations(range(8), 2),
        key=lambda pair: abs(np.linalg.det(S[list(pair)])),
    )
    placement = qr_placement(S, 2)
    assert set(placement.indices) == set(best) == {4, 5}
    assert placement.indices == (5, 4)  # the longer first


def _orthogonal_signals(n: int, count: int, seed: int) -> np.ndarray:
    """``count`` exactly orthogonal zero-mean signals of ``n`` samples, unit norm."""
    rng = np.random.default_rng(seed)
    raw = rng.standard_normal((n, count + 1))
    raw[:, 0] = 1.0
    q, _ = np.linalg.qr(raw)
    signals: np.ndarray = q[:, 1:]
    return signals


def test_greedy_equals_exhaustive_search_for_two_of_eight() -> None:
    """Y = 3 x1 + 2 x6 + 1 x3 with orthogonal candidate signals (train = test): the fit of a
    set adds the shares of its members, so forward selection is optimal. Exhaustive search
    of the 28 pairs agrees; the fits are those of the shares in closed form."""
    X = _orthogonal_signals(400, 8, 3)
    weights = np.zeros(8)
    weights[[1, 6, 3]] = [3.0, 2.0, 1.0]
    Y = (X @ weights)[:, None]
    score = held_out_fit(X, Y, X, Y)
    best = max(itertools.combinations(range(8), 2), key=lambda pair: score(list(pair)))
    placement = greedy_placement(score, 8, 2)
    assert placement.method is PlacementMethod.GREEDY
    assert placement.indices == (1, 6)
    assert set(best) == {1, 6}
    # fit = 100 (1 - ||residual|| / ||Y||): residual norms sqrt(4 + 1) and 1 of sqrt(14).
    total = np.sqrt(14.0)
    expected = (100 * (1 - np.sqrt(5.0) / total), 100 * (1 - 1.0 / total))
    assert placement.criterion == pytest.approx(expected, rel=1e-12)


def test_greedy_on_held_out_data_prefers_the_signal_to_a_copy_of_the_noise() -> None:
    """Candidate 0 fits the training noise exactly but is unrelated on the test record;
    candidate 2 carries the signal: the held-out score picks 2."""
    rng = np.random.default_rng(4)
    n = 500
    signal_a, signal_b = rng.standard_normal(n), rng.standard_normal(n)
    noise_a, noise_b = rng.standard_normal(n), rng.standard_normal(n)
    Xa = np.column_stack([noise_a, rng.standard_normal(n), signal_a])
    Xb = np.column_stack([rng.standard_normal(n), rng.standard_normal(n), signal_b])
    Ya = (0.5 * signal_a + 2.0 * noise_a)[:, None]
    Yb = (0.5 * signal_b + 0.01 * noise_b)[:, None]
    placement = greedy_placement(held_out_fit(Xa, Ya, Xb, Yb), 3, 1)
    assert placement.indices == (2,)


def test_lags_let_the_predictor_see_a_delay() -> None:
    """y[k] = x[k - 2]: with three lags the fit is perfect, with one it is not."""
    rng = np.random.default_rng(5)
    x = rng.standard_normal((300, 2))
    y = np.concatenate([[0.0, 0.0], x[:-2, 1]])[:, None]
    assert held_out_fit(x, y, x, y, lags=3)([1]) == pytest.approx(100.0, abs=1e-9)
    assert held_out_fit(x, y, x, y, lags=1)([1]) < 20.0


def test_uniform_layout_and_errors() -> None:
    assert uniform_layout(60, 4) == (7, 22, 37, 52)
    assert uniform_layout(8, 8) == tuple(range(8))
    S = np.eye(3)
    with pytest.raises(ValidationError, match="k: expected at most the 3 candidates, got 4"):
        qr_placement(S, 4)
    with pytest.raises(ValidationError, match="k: expected a positive integer"):
        qr_placement(S, 0)
    with pytest.raises(ValidationError, match=r"names: expected one per candidate \(3\), got 2"):
        qr_placement(S, 1, names=["a", "b"])
    x = np.ones((10, 2))
    with pytest.raises(ValidationError, match="test_inputs: expected 2 candidates"):
        held_out_fit(x, x, np.ones((10, 3)), x)
    with pytest.raises(ValidationError, match="train_outputs: expected the 10 samples"):
        held_out_fit(x, np.ones((9, 2)), x, x)
    with pytest.raises(ValidationError, match="test_outputs: an output is constant"):
        held_out_fit(x, x, x, x)
