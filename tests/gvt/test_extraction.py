"""extract_modes by pLSCF and by the subspace route: a known system, noise, the measured beam."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import scipy.signal

from fusevib.analysis.frequency import FrequencyResponse, FrfQuantity
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.gvt.extraction import ModalMethod, extract_modes, infer_quantity
from fusevib.gvt.modeset import mac
from fusevib.report.gvt import GVT_DATA

BEAM = GVT_DATA / "beam_frf.uff"

# Four masses in a chain, proportional damping C = a M + b K (so real mode shapes).
M = np.diag([2.0, 1.5, 1.0, 1.2])
K = 1.0e5 * np.array(
    [[3.0, -1.5, 0.0, 0.0], [-1.5, 2.5, -1.0, 0.0], [0.0, -1.0, 2.0, -1.0], [0.0, 0.0, -1.0, 1.5]]
)
C = 1.0 * M + 2.0e-4 * K
F = np.linspace(1.0, 150.0, 300)
DOFS = ("1+z", "2+z", "3+z", "4+z")
#: Highest order for the synthetic cases (4 modes; keeps the subspace sweep short).
ORDER = 24


def exact_modes() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Natural frequencies (Hz), damping ratios from the state matrix; shapes from (K, M)."""
    n = M.shape[0]
    state = np.block(
        [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]
    )
    lam = scipy.linalg.eig(state, right=False)
    lam = np.sort_complex(lam[lam.imag > 0])
    lam = lam[np.argsort(np.abs(lam))]
    _, shapes = scipy.linalg.eigh(K, M)
    return np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam), shapes


def synthetic(noise: float = 0.0, inputs: tuple[int, ...] = (0, 1)) -> FrequencyResponse:
    H = np.stack(
        [np.linalg.solve(K - w**2 * M + 1j * w * C, np.eye(4)[:, inputs]) for w in 2 * np.pi * F]
    )
    if noise:
        rng = np.random.default_rng(7)
        scale = noise * np.sqrt(np.mean(np.abs(H) ** 2) / 2)
        H = H + scale * (rng.standard_normal(H.shape) + 1j * rng.standard_normal(H.shape))
    return FrequencyResponse(F, H, DOFS, tuple(DOFS[i] for i in inputs), ("m",) * 4, ("N",) * 2)


@pytest.mark.parametrize("method", list(ModalMethod))
def test_noise_free_modes_match_the_matrices(method):
    fn, zeta, shapes = exact_modes()
    result = extract_modes(synthetic(), method=method, max_order=ORDER)
    modes = result.modes
    assert modes.dof_labels == DOFS
    assert result.reference_labels == ("1+z", "2+z")
    assert modes.n_modes == 4
    np.testing.assert_allclose(modes.natural_frequencies_hz, fn, rtol=1e-6)
    np.testing.assert_allclose(modes.damping_ratios, zeta, rtol=1e-5)
    assert np.all(np.diag(mac(modes.mode_shapes, shapes)) > 0.999)
    assert result.participation_factors.shape == (2, 4)
    assert result.quantity is FrfQuantity.RECEPTANCE


@pytest.mark.parametrize("method", list(ModalMethod))
def test_one_percent_noise_stays_within_the_stated_bounds(method):
    # Complex Gaussian noise of 1 % of the rms FRF on every sample: frequencies within
    # 0.2 %, damping within 10 %, MAC above 0.999 (over seeds 0-7 the worst were 7.4e-4,
    # 2.6 % and 0.99991).
    fn, zeta, shapes = exact_modes()
    modes = extract_modes(synthetic(noise=0.01), method=method, n_modes=4, max_order=ORDER).modes
    np.testing.assert_allclose(modes.natural_frequencies_hz, fn, rtol=2e-3)
    np.testing.assert_allclose(modes.damping_ratios, zeta, rtol=0.1)
    assert np.all(np.diag(mac(modes.mode_shapes, shapes)) > 0.999)


def test_roving_hammer_shapes_are_over_the_inputs():
    # One accelerometer (DOF 1), the hammer at every DOF: H is (n_f, 1, 4); by reciprocity the
    # shapes are over the inputs.
    fn, _, shapes = exact_modes()
    full = synthetic(inputs=(0, 1, 2, 3))
    rove = FrequencyResponse(F, full.H[:, :1, :], ("1+z",), DOFS)
    result = extract_modes(rove, method=ModalMethod.LSCF, max_order=ORDER)
    assert result.modes.dof_labels == DOFS
    assert result.reference_labels == ("1+z",)
    np.testing.assert_allclose(result.modes.natural_frequencies_hz, fn, rtol=1e-6)
    assert np.all(np.diag(mac(result.modes.mode_shapes, shapes)) > 0.999)


def test_band_limits_the_modes():
    # Only the two modes inside 35-80 Hz; the two outside are left to computational poles and
    # the residual terms, so the in-band ones are no longer exact (3e-5 measured): 1e-4.
    fn, _, _ = exact_modes()
    modes = extract_modes(synthetic(), fmin_hz=35.0, fmax_hz=80.0, max_order=ORDER).modes
    np.testing.assert_allclose(modes.natural_frequencies_hz, fn[1:3], rtol=1e-4)


def peak_picked_beam() -> tuple[FrequencyResponse, np.ndarray]:
    from fusevib.io.frf_file import read_frf

    frf = read_frf(BEAM)
    total = np.log(np.abs(frf.H).sum(axis=(1, 2)))
    peaks, _ = scipy.signal.find_peaks(total, prominence=1.0)
    return frf, np.asarray(frf.frequencies_hz)[peaks]


@pytest.mark.parametrize("method", list(ModalMethod))
def test_measured_beam_modes_are_at_the_peaks(method):
    frf, peaks = peak_picked_beam()
    np.testing.assert_array_equal(peaks, [52.0, 142.0, 279.0, 460.0, 687.0, 959.0])
    modes = extract_modes(frf, method=method, fmin_hz=10.0, quantity=FrfQuantity.ACCELERANCE)
    found = modes.modes.natural_frequencies_hz
    assert found.shape == (6,)
    # Within one frequency bin (1 Hz) of the peak of sum |H|.
    assert np.max(np.abs(found - peaks)) <= 1.0
    assert np.all((modes.modes.damping_ratios > 0) & (modes.modes.damping_ratios < 0.01))


def test_infer_quantity_from_units():
    def frf(unit: str) -> FrequencyResponse:
        return FrequencyResponse(F[:2], np.ones((2, 1, 1)), ("1+z",), ("1+z",), (unit,), ("N",))

    assert infer_quantity(frf("m")) is FrfQuantity.RECEPTANCE
    assert infer_quantity(frf("m/s")) is FrfQuantity.MOBILITY
    assert infer_quantity(frf("m/s^2")) is FrfQuantity.ACCELERANCE
    assert infer_quantity(frf("V")) is None


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"fmin_hz": 80.0, "fmax_hz": 40.0}, ValidationError, "fmin_hz: expected below fmax_hz"),
        ({"fmin_hz": 10.0, "fmax_hz": 11.0}, ValidationError, "at least 8 FRF frequencies"),
        ({"n_modes": 0}, ValidationError, "n_modes: expected a positive integer"),
        ({"max_order": 2}, ValidationError, "max_order: expected an integer >= 4"),
        ({"method": "lscf"}, ValidationError, "method: expected a ModalMethod"),
        ({"fmax_hz": 6.0}, ValidationError, "max_order: order 24 needs at least 19 frequencies"),
        ({"n_modes": 9, "max_order": 12}, ModelError, "n_modes: asked for 9 modes"),
    ],
)
def test_bad_arguments(kwargs, error, match):
    with pytest.raises(error, match=match):
        extract_modes(synthetic(), **{"max_order": ORDER, **kwargs})
