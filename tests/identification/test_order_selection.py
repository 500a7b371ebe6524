"""The held-out order selection's grid and split (closed-form expectations)."""

import itertools

import numpy as np

from fusevib.identification.experiments import as_experiments
from fusevib.identification.order_selection import (
    EXHAUSTIVE_ORDERS,
    HOLDOUT_FRACTION,
    held_out_split,
    order_grid,
)


def test_the_order_grid_is_exhaustive_then_grows_by_a_quarter() -> None:
    grid = order_grid(40)
    assert grid[:EXHAUSTIVE_ORDERS] == list(range(1, EXHAUSTIVE_ORDERS + 1))
    tail = grid[EXHAUSTIVE_ORDERS - 1 : -1]  # from the last exhaustive order, before the clamp
    assert all(1.2 <= b / a <= 1.3 for a, b in itertools.pairwise(tail))
    assert grid[-1] == 40
    assert grid == sorted(set(grid))
    assert order_grid(5) == [1, 2, 3, 4, 5]
    assert order_grid(1) == [1]


def test_one_record_holds_out_its_last_quarter_and_several_their_last() -> None:
    rng = np.random.default_rng(0)
    u, y = rng.standard_normal((400, 2)), rng.standard_normal((400, 1))
    train, held_u, held_y = held_out_split(as_experiments(u, y))
    cut = round(400 * (1.0 - HOLDOUT_FRACTION))
    assert list(train.n_samples) == [cut]
    assert held_u.shape == (400 - cut, 2)
    assert held_y.shape == (400 - cut, 1)
    data = as_experiments([u[:200], u[200:]], [y[:200], y[200:]])
    train, held_u, _ = held_out_split(data)
    assert train.n_experiments == 1
    np.testing.assert_array_equal(held_u, data.u[1])
