import numpy as np
import pytest

from fusevib.core.propagation import equal_length_batches, propagate, propagate_outputs

from .test_recursion import _state_loop


def _modal_like(rng: np.random.Generator, rigid: bool) -> np.ndarray:
    """A block-diagonal transition matrix of damped modes, with a rigid-body Jordan block."""
    blocks = []
    for theta in (0.05, 0.3, 1.1):
        r = 0.995
        c, s = r * np.cos(theta), r * np.sin(theta)
        blocks.append(np.array([[c, s], [-s, c]]))
    if rigid:
        blocks.append(np.array([[1.0, 1e-3], [0.0, 1.0]]))  # a free mode: double pole at 1
    n = 2 * len(blocks)
    A = np.zeros((n, n))
    for i, block in enumerate(blocks):
        A[2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = block
    order = rng.permutation(n)  # the groups need not be contiguous
    return A[np.ix_(order, order)]


@pytest.mark.parametrize("rigid", [False, True])
def test_propagate_and_outputs_equal_the_loop_with_and_without_a_defective_block(
    rng: np.random.Generator, rigid: bool
) -> None:
    A = _modal_like(rng, rigid)
    n = A.shape[0]
    if rigid:
        assert np.linalg.cond(np.linalg.eig(A)[1]) > 1e8  # the modal scan alone cannot do it
    inputs = rng.standard_normal((700, 2))
    G = rng.standard_normal((n, 2))
    C = rng.standard_normal((3, n))
    x0 = rng.standard_normal(n)
    expected = _state_loop(A, inputs @ G.T, x0)
    scale = np.abs(expected).max()
    assert np.allclose(propagate(A, inputs @ G.T, x0), expected, rtol=0, atol=1e-10 * scale)
    y = propagate_outputs(A, inputs, G, C, x0)
    assert np.allclose(y, expected @ C.T, rtol=0, atol=1e-10 * np.abs(expected @ C.T).max())


def test_equal_length_batches_group_by_length_in_order_and_bound_the_size() -> None:
    lengths = [5, 3, 5, 5, 3, 7, 5]
    records = [np.zeros((n, 2)) for n in lengths]
    batches = list(equal_length_batches(records, 2))
    assert batches == [[0, 2], [3, 6], [1, 4], [5]]
    assert list(equal_length_batches([], 4)) == []
