"""FRF estimation: exact FRFs of a 2-DOF system, noise biases, Welch bias, and pyFRF on real hits.

The reference is the receptance of ``M q'' + C q' + K q = f`` from its matrices,
``H(f) = (K - w^2 M + i w C)^-1``, computed here independently of the estimator.

Random error (Bendat & Piersol, *Random Data*, 4th ed., 2010, Table 9.6): for one input, the
normalised random error of ``|H1|`` is ``eps = sqrt((1 - g^2) / (2 n_avg g^2))`` and the
standard deviation of its phase (rad) is the same number, so ``E|H1 - H|^2 / |H|^2 = 2 eps^2``.
"""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.gvt.frf_estimate import FrfEstimator, estimate_frf
from fusevib.gvt.windows import Window
from fusevib.report.gvt import GVT_DATA

M = np.diag([2.0, 1.0])  # kg
K = np.array([[6000.0, -2000.0], [-2000.0, 2000.0]])  # N/m
C = 0.002 * K + 1.0 * M  # N s/m, Rayleigh: zeta = 0.071 and 0.047
DT = 0.01  # s
HITS = GVT_DATA / "impact_hits.npz"


def exact_frf(frequencies_hz: np.ndarray) -> np.ndarray:
    """Receptance (m/N) from the matrices, shape (n_f, 2, 2)."""
    w = 2.0 * np.pi * np.asarray(frequencies_hz, dtype=float)[:, None, None]
    return np.linalg.inv(K[None] - w**2 * M[None] + 1j * w * C[None])


def periodic_blocks(
    rng: np.random.Generator,
    n_blocks: int,
    n_samples: int,
    inputs: list[int],
    *,
    input_noise: float = 0.0,
    output_noise: float = 0.0,
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Periodic random excitation: each block holds whole periods, so its DFT has no leakage.

    ``U_k`` is complex Gaussian with ``E|U_k|^2 = 2`` at every bin but DC and Nyquist,
    ``Y_k = H(f_k) U_k``; noise of ``E|N_k|^2 = 2 noise^2`` is added to the measured input or
    output spectra.
    """
    n_f = n_samples // 2 + 1
    H = exact_frf(np.fft.rfftfreq(n_samples, DT))[:, :, inputs]

    def gaussian(*shape: int) -> np.ndarray:
        z = rng.normal(size=(n_f, *shape)) + 1j * rng.normal(size=(n_f, *shape))
        z[0] = z[-1] = 0.0
        return z

    xs, ys = [], []
    for _ in range(n_blocks):
        U = gaussian(len(inputs))
        Y = np.einsum("foi,fi->fo", H, U) + output_noise * gaussian(2)
        X = U + input_noise * gaussian(len(inputs))
        xs.append(np.fft.irfft(X, n_samples, axis=0))
        ys.append(np.fft.irfft(Y, n_samples, axis=0))
    return xs, ys


@pytest.mark.parametrize("estimator", list(FrfEstimator))
def test_noise_free_records_give_the_exact_frf_and_unit_coherence(
    estimator: FrfEstimator, rng: np.random.Generator
) -> None:
    xs, ys = periodic_blocks(rng, 8, 128, inputs=[0])
    result = estimate_frf(xs, ys, dt_s=DT, estimator=estimator)
    f = result.frf.frequencies_hz
    inner = slice(1, -1)  # DC and Nyquist carry no excitation
    np.testing.assert_allclose(
        result.frf.H[inner], exact_frf(f)[inner][:, :, :1], rtol=1e-9, atol=0.0
    )
    np.testing.assert_allclose(result.coherence[inner], 1.0, atol=1e-12)
    assert result.n_averages == 8
    assert result.frf.H.shape == (65, 2, 1)


@pytest.mark.parametrize("estimator", list(FrfEstimator))
def test_two_inputs_two_outputs_noise_free_is_exact(
    estimator: FrfEstimator, rng: np.random.Generator
) -> None:
    xs, ys = periodic_blocks(rng, 6, 128, inputs=[0, 1])
    result = estimate_frf(xs, ys, dt_s=DT, estimator=estimator)
    f = result.frf.frequencies_hz
    np.testing.assert_allclose(result.frf.H[1:-1], exact_frf(f)[1:-1], rtol=1e-9)
    np.testing.assert_allclose(result.coherence[1:-1], 1.0, atol=1e-12)  # multiple coherence
    assert result.ordinary_coherence.shape == (65, 2, 2)


def test_output_noise_h1_is_unbiased_within_the_random_error(rng: np.random.Generator) -> None:
    n_avg, noise = 64, 1e-5  # m: the coherence spans 2e-4 to 0.99999 over the band
    xs, ys = periodic_blocks(rng, n_avg, 256, inputs=[0], output_noise=noise)
    h1 = estimate_frf(xs, ys, dt_s=DT)
    h2 = estimate_frf(xs, ys, dt_s=DT, estimator=FrfEstimator.H2)
    inner = slice(1, -1)
    H = exact_frf(h1.frf.frequencies_hz)[inner][:, :, 0]
    # true coherence: Gvv / (Gvv + Gnn) with Guu = 2, Gnn = 2 noise^2
    g2 = np.abs(H) ** 2 / (np.abs(H) ** 2 + noise**2)
    eps = np.sqrt((1.0 - g2) / (2.0 * n_avg * g2))
    # complex error normalised: real part ~ relative magnitude error, imaginary ~ phase (rad),
    # each of standard deviation eps to first order
    z = (h1.frf.H[inner][:, :, 0] - H) / (H * eps)
    # H1 unbiased: the mean of 254 normalised errors is 0 within 4 standard errors
    assert abs(z.real.mean()) < 4.0 / np.sqrt(z.size)
    assert abs(z.imag.mean()) < 4.0 / np.sqrt(z.size)
    # and its spread is the predicted one: E|z|^2 = 2 (chi-square, 508 degrees: +-0.4 is 4.5 sigma)
    assert 1.6 < np.mean(np.abs(z) ** 2) < 2.4
    # H2 is biased high by Gnn / Gvv = (1 - g^2) / g^2 (B&P eq. 9.77)
    ratio = np.abs(h2.frf.H[inner][:, :, 0]) / np.abs(H)
    expected = 1.0 / g2
    mid = (g2 > 0.3) & (g2 < 0.7)
    assert mid.sum() > 20
    assert np.median(ratio[mid] / expected[mid]) == pytest.approx(1.0, abs=0.1)
    assert np.median(ratio[mid]) > 1.4  # clearly biased, where H1 is not


def test_input_noise_biases_h1_low_and_leaves_h2_unbiased(rng: np.random.Generator) -> None:
    n_avg, rho = 64, 0.25  # noise-to-signal ratio Gmm / Guu on the measured force
    xs, ys = periodic_blocks(rng, n_avg, 256, inputs=[0], input_noise=np.sqrt(rho))
    h1 = estimate_frf(xs, ys, dt_s=DT)
    h2 = estimate_frf(xs, ys, dt_s=DT, estimator=FrfEstimator.H2)
    hv = estimate_frf(xs, ys, dt_s=DT, estimator=FrfEstimator.HV)
    inner = slice(1, -1)
    H = np.abs(exact_frf(h1.frf.frequencies_hz)[inner][:, :, 0])
    r1 = np.abs(h1.frf.H[inner][:, :, 0]) / H
    r2 = np.abs(h2.frf.H[inner][:, :, 0]) / H
    # E[H1] = H Guu / (Guu + Gmm) = H / (1 + rho): 0.8 here. The coherence is then
    # 1 / (1 + rho) at every frequency, so eps = sqrt(rho / (2 n_avg)) = 0.044 per value and
    # the mean of 254 values has a standard error of 0.0028.
    eps = np.sqrt(rho / (2.0 * n_avg))
    standard_error = eps / np.sqrt(r1.size)
    assert r1.mean() == pytest.approx(1.0 / (1.0 + rho), abs=5.0 * standard_error + 1.0 / n_avg)
    assert r2.mean() == pytest.approx(1.0, abs=5.0 * standard_error + 1.0 / n_avg)
    np.testing.assert_allclose(h1.coherence[inner], 1.0 / (1.0 + rho), atol=0.2)
    # Hv lies between them
    rv = np.abs(hv.frf.H[inner][:, :, 0]) / H
    assert r1.mean() < rv.mean() < r2.mean()


def test_welch_hann_segments_of_one_random_record(rng: np.random.Generator) -> None:
    """One long random record in Hann-windowed Welch segments: bias plus random error.

    The expected segment cross-spectrum is the exact FRF smoothed by the kernel ``|W(f)|^2``
    of the window (white input), so to second order the bias is ``(s^2 / 2) H''(f)``, with
    ``s^2`` the kernel's second moment. For the periodic Hann window over ``T = L dt``,
    ``s^2 = int |w'|^2 / (4 pi^2 int w^2) = 1 / (3 T^2)`` (derived for this test; for one
    mode at its peak it gives ``(4/3) (df / B_r)^2``, ``B_r = 2 zeta f_n``). ``H''`` is taken
    from the exact FRF by central differences.
    """
    n, length = 2**17, 2048
    f_long = np.fft.rfftfreq(n, DT)
    U = rng.normal(size=f_long.size) + 1j * rng.normal(size=f_long.size)
    U[0] = U[-1] = 0.0
    x = np.fft.irfft(U, n)
    y = np.fft.irfft(exact_frf(f_long)[:, :, 0] * U[:, None], n, axis=0)
    result = estimate_frf(
        x,
        y,
        dt_s=DT,
        segment_samples=length,
        overlap=0.5,
        excitation_window=Window.hann(),
        response_window=Window.hann(),
    )
    assert result.n_averages == 127  # (2^17 - 2048) / 1024 + 1
    f = result.frf.frequencies_hz
    inner = slice(1, -1)
    H = exact_frf(f)[:, :, 0]
    step = (f[1] - f[0]) / 20.0
    second = (
        exact_frf(f + step)[:, :, 0] - 2.0 * H + exact_frf(np.abs(f - step))[:, :, 0]
    ) / step**2
    s2 = 1.0 / (3.0 * (length * DT) ** 2)
    bias = 0.5 * s2 * np.abs(second / H)
    error = np.abs(result.frf.H[:, :, 0] - H) / np.abs(H)
    eps = result.random_error()
    # 4.5 standard deviations of the complex error (sqrt(2) eps) over 2 x 1023 values
    assert np.all(error[inner] <= bias[inner] + 4.5 * np.sqrt(2.0) * eps[inner])
    assert bias[inner].max() < 0.02  # the bound is tight enough to mean something


def test_estimator_errors_name_the_argument(rng: np.random.Generator) -> None:
    xs, ys = periodic_blocks(rng, 3, 64, inputs=[0, 1])
    three_outputs = [np.column_stack([y, y[:, 0]]) for y in ys]
    with pytest.raises(ValidationError, match="H2 with 2 inputs needs as many outputs"):
        estimate_frf(xs, three_outputs, dt_s=DT, estimator=FrfEstimator.H2)
    with pytest.raises(ValidationError, match="singular"):
        estimate_frf(xs[0], ys[0], dt_s=DT)  # one average, two inputs
    with pytest.raises(ValidationError, match="response: expected 3 records"):
        estimate_frf(xs, ys[:2], dt_s=DT)
    with pytest.raises(ValidationError, match="record 1: excitation has 64 samples"):
        estimate_frf(xs, [ys[0], ys[1][:50], ys[2]], dt_s=DT)
    with pytest.raises(ValidationError, match="segment_samples: expected 2 to 64"):
        estimate_frf(xs, ys, dt_s=DT, segment_samples=65)
    with pytest.raises(ValidationError, match="dt_s"):
        estimate_frf(xs, ys, dt_s=0.0)
    with pytest.raises(ValidationError, match="estimator"):
        estimate_frf(xs, ys, dt_s=DT, estimator="h1")  # type: ignore[arg-type]
    with pytest.raises(ValidationError, match="random_error"):
        estimate_frf(xs, ys, dt_s=DT).random_error()


def test_measured_hammer_hits_agree_with_pyfrf() -> None:
    """pyFRF's showcase: force window 0.01, exponential window 0.01, 5 linear averages.

    pyFRF multiplies its estimates by ``frf_norm = (2 / sum(w_resp)) / (2 / N)``, the ratio of
    the windows' amplitude corrections (``N / sum(w_exp) = 4.651`` here); fusevib does not,
    since an exponential window on a decaying response adds damping but does not rescale the
    residues. With that constant divided out the two agree to rounding.
    """
    import pyFRF

    data = np.load(HITS)
    force, accel, dt = data["force"], data["response"], float(data["dt_s"])
    ours = estimate_frf(
        list(force),
        list(accel),
        dt_s=dt,
        excitation_window=Window.force(0.01),
        response_window=Window.exponential(0.01),
    )
    h2 = estimate_frf(
        list(force),
        list(accel),
        dt_s=dt,
        estimator=FrfEstimator.H2,
        excitation_window=Window.force(0.01),
        response_window=Window.exponential(0.01),
    )
    theirs = pyFRF.FRF(
        sampling_freq=round(1.0 / dt),
        exc=force,
        resp=accel,
        window=("force:0.01", "exponential:0.01"),
        exc_type="f",
        resp_type="a",
    )
    n = force.shape[1]
    norm = n / Window.exponential(0.01).samples(n).sum()
    assert theirs.frf_norm == pytest.approx(norm, rel=1e-12)
    H_theirs = theirs.get_FRF(frf_estimator="H1", frf_form="accelerance")[0, 0] / norm
    H2_theirs = theirs.get_FRF(frf_estimator="H2", frf_form="accelerance")[0, 0] / norm
    coherence_theirs = theirs.get_coherence()[0]
    assert ours.n_averages == 5
    np.testing.assert_allclose(ours.frf.frequencies_hz, theirs.get_f_axis(), rtol=1e-12)
    band = ours.coherence[:, 0] > 0.9
    band[0] = False  # DC: pyFRF's accelerance conversion divides by w = 0
    assert band.sum() > 0.9 * band.size
    rel = np.abs(ours.frf.H[band, 0, 0] - H_theirs[band]) / np.abs(H_theirs[band])
    rel2 = np.abs(h2.frf.H[band, 0, 0] - H2_theirs[band]) / np.abs(H2_theirs[band])
    assert rel.max() < 1e-9
    assert rel2.max() < 1e-9
    np.testing.assert_allclose(ours.coherence[1:, 0], coherence_theirs[1:], atol=1e-9)
