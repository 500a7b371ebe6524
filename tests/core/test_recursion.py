import numpy as np
import pytest

from fusevib.core.recursion import BLOCK, filter_shared_into, first_order_scan, linear_scan


def loop(poles: np.ndarray, forcing: np.ndarray, initial: np.ndarray) -> np.ndarray:
    """xi[k+1] = poles xi[k] + forcing[k], one sample at a time (the definition)."""
    xi = np.empty(forcing.shape, dtype=complex)
    state = initial.astype(complex)
    for k in range(forcing.shape[0]):
        xi[k] = state
        state = poles[:, None] * state + forcing[k]
    return xi


POLES = np.array([0.9999 * np.exp(0.03j), 0.98 * np.exp(0.5j), 0.5, -0.3, 0.0])


def filter_parts(poles, u, initial=None, imaginary=None):
    """filter_shared_into on time-first ``u`` (N, c): each pole's (Re, Im) time-first, and the end."""
    imaginary = [True] * poles.size if imaginary is None else imaginary
    real = [np.empty(u.T.shape) for _ in poles]
    imag = [np.empty(u.T.shape) if keep else None for keep in imaginary]
    after = filter_shared_into(poles, np.ascontiguousarray(u.T), real, imag, initial)
    parts = [(re.T, None if im is None else im.T) for re, im in zip(real, imag, strict=True)]
    return parts, after


@pytest.mark.parametrize("n_samples", [1, 2, BLOCK - 1, BLOCK, BLOCK + 1, 3 * BLOCK**2 + 5])
def test_scan_equals_the_sample_by_sample_recursion(
    n_samples: int, rng: np.random.Generator
) -> None:
    forcing = rng.standard_normal((n_samples, POLES.size, 3))
    initial = rng.standard_normal((POLES.size, 3))
    expected = loop(POLES, forcing, initial)
    got = first_order_scan(POLES, forcing, initial)
    assert got.shape == expected.shape
    assert np.allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    parts, after = filter_parts(POLES, forcing[:, 0, :], imaginary=list(POLES.imag != 0))
    shared_forcing = np.repeat(forcing[:, :1, :], POLES.size, axis=1)
    expected_shared = loop(POLES, shared_forcing, np.zeros((POLES.size, 3)))
    following = POLES[:, None] * expected_shared[-1] + forcing[-1, 0]  # xi[N]
    scale = max(np.abs(expected_shared).max(), 1.0)
    for q, (real_part, imag_part) in enumerate(parts):
        assert np.allclose(real_part, expected_shared[:, q].real, rtol=0, atol=1e-12 * scale)
        if POLES[q].imag != 0:
            assert imag_part is not None
            assert np.allclose(imag_part, expected_shared[:, q].imag, rtol=0, atol=1e-12 * scale)
    assert np.allclose(after, following, rtol=0, atol=1e-12 * scale)


def test_shared_filters_refuse_an_output_they_cannot_write_into():
    u = np.zeros((3, 40))
    strided = np.zeros((40, 3)).T  # the right shape, but not C-contiguous
    with pytest.raises(ValueError, match=r"out_real: expected C-contiguous arrays, got a strided"):
        filter_shared_into(np.array([0.5]), u, [strided], [None])
    with pytest.raises(ValueError, match=r"out_imag: expected one array per pole \(1\), got 0"):
        filter_shared_into(np.array([0.5]), u, [np.empty((3, 40))], [])


def test_shared_filters_over_no_samples_end_where_they_start():
    initial = np.array([[1.0 + 2.0j, -1.0]])
    after = filter_shared_into(
        np.array([0.5]), np.zeros((2, 0)), [np.empty((2, 0))], [None], initial
    )
    assert np.array_equal(after, initial)


def test_two_dimensional_forcing_keeps_its_shape(rng: np.random.Generator) -> None:
    forcing = rng.standard_normal((100, 2))
    got = first_order_scan(np.array([0.5, 0.9]), forcing)
    assert got.shape == (100, 2)
    assert np.isrealobj(got)
    assert np.allclose(
        got, loop(np.array([0.5, 0.9]), forcing[:, :, None], np.zeros((2, 1)))[:, :, 0].real
    )


@pytest.mark.parametrize("n_samples", [1, BLOCK, 5 * BLOCK + 3])
def test_linear_scan_handles_a_defective_matrix(n_samples: int, rng: np.random.Generator) -> None:
    Phi = np.array([[0.9, 1.0, 0.0], [0.0, 0.9, 0.2], [0.0, 0.0, -0.5]])  # Jordan block at 0.9
    forcing = rng.standard_normal((n_samples, 3))
    initial = rng.standard_normal(3)
    expected = np.empty((n_samples, 3))
    state = initial.copy()
    for k in range(n_samples):
        expected[k] = state
        state = Phi @ state + forcing[k]
    got = linear_scan(Phi, forcing, initial)
    assert np.allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def _state_loop(A: np.ndarray, forcing: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """x[k+1] = A x[k] + forcing[k], the definition."""
    x = np.empty(forcing.shape)
    state = x0.copy()
    for k in range(forcing.shape[0]):
        x[k] = state
        state = A @ state + forcing[k]
    return x


def test_shared_filters_start_from_a_given_state():
    # A chunk of a long record continues from the state the previous chunk ended in.
    rng = np.random.default_rng(11)
    forcing = rng.standard_normal((500, 1, 4))
    initial = rng.standard_normal((POLES.size, 4)) + 1j * rng.standard_normal((POLES.size, 4))
    shared = np.repeat(forcing, POLES.size, axis=1)
    expected = loop(POLES, shared, initial)
    scale = np.abs(expected).max()
    parts, after = filter_parts(POLES, forcing[:, 0], initial)
    for q, (real_part, imag_part) in enumerate(parts):
        assert np.allclose(real_part, expected[:, q].real, rtol=0, atol=1e-12 * scale)
        assert imag_part is not None  # a complex start makes even a real pole's state complex
        assert np.allclose(imag_part, expected[:, q].imag, rtol=0, atol=1e-12 * scale)
    assert np.allclose(after, POLES[:, None] * expected[-1] + forcing[-1, 0], atol=1e-12 * scale)
