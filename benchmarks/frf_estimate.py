"""FRF estimation benchmark: fusevib's ``estimate_frf`` against pyFRF, same data, one run.

Cases:

1. **impact**: pyFRF's showcase, five measured hammer hits (25.6 kHz, 1 s each, vendored in
   ``src/fusevib/report/data/gvt/impact_hits.npz``), force window 0.01, exponential window 0.01, H1 and
   coherence from 5 linear averages;
2. **random MIMO**: 3 uncorrelated random forces and 12 responses of a random lightly damped
   system, 2**17 samples at 1 kHz, Hann-windowed Welch segments of 2048 samples, 50 % overlap
   (127 averages), H1 and multiple coherence.

Time: after one warm-up call, the best of ``--repeat`` runs of the whole estimate (spectra, H1, coherence) from the
arrays in memory; "ratio" is pyFRF's time over fusevib's. Agreement: the largest relative
difference of H1 over the frequencies where the coherence exceeds 0.9 (DC excluded), after
dividing pyFRF's estimate by its ``frf_norm`` (the ratio of the windows' amplitude
corrections, 4.651 for case 1 and 1 for case 2, which fusevib does not apply: see
``tests/gvt/test_frf_estimate.py``). Case 2 is also compared with numpy's symmetric Hann
window (pyFRF's) substituted for fusevib's periodic one, which isolates that difference.

Run (pyFRF is a test extra)::

    python benchmarks/frf_estimate.py            # print the table
    python benchmarks/frf_estimate.py --record   # and store it under 'frf_estimate'
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from unittest import mock

import numpy as np

from fusevib.gvt.frf_estimate import estimate_frf
from fusevib.gvt.windows import Window, WindowKind
from fusevib.report.gvt import GVT_DATA

HITS = GVT_DATA / "impact_hits.npz"


def best_time(function: Callable[[], object], repeat: int) -> float:
    """Best wall time (s) of ``repeat`` calls."""
    function()  # warm-up: imports, FFT plans
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def impact_case(repeat: int) -> list[str]:
    import pyFRF

    data = np.load(HITS)
    force, accel, dt = data["force"], data["response"], float(data["dt_s"])

    def ours() -> tuple[np.ndarray, np.ndarray]:
        r = estimate_frf(
            list(force),
            list(accel),
            dt_s=dt,
            excitation_window=Window.force(0.01),
            response_window=Window.exponential(0.01),
        )
        return np.asarray(r.frf.H[:, 0, 0]), np.asarray(r.coherence[:, 0])

    def theirs() -> tuple[np.ndarray, np.ndarray, float]:
        p = pyFRF.FRF(
            sampling_freq=round(1.0 / dt),
            exc=force,
            resp=accel,
            window=("force:0.01", "exponential:0.01"),
            exc_type="f",
            resp_type="d",  # no receptance conversion: H1 as measured (accelerance)
        )
        return p.get_FRF(frf_estimator="H1")[0, 0], p.get_coherence()[0], p.frf_norm

    t_ours, t_theirs = best_time(ours, repeat), best_time(theirs, repeat)
    (H, gamma), (H_p, gamma_p, norm) = ours(), theirs()
    band = gamma > 0.9
    band[0] = False
    rel = np.abs(H[band] - H_p[band] / norm) / np.abs(H_p[band] / norm)
    return [
        "impact, 5 hits x 25,600 samples, SISO, force + exponential windows",
        f"{t_ours * 1e3:.1f}",
        f"{t_theirs * 1e3:.1f}",
        f"{t_theirs / t_ours:.2f}",
        f"{rel.max():.1e} ({band.sum()} of {band.size} bins)",
        f"{np.abs(gamma[1:] - gamma_p[1:]).max():.1e}",
    ]


def random_case(repeat: int) -> list[str]:
    import pyFRF

    rng = np.random.default_rng(7)
    n, length, dt, n_in, n_out, n_modes = 2**17, 2048, 1e-3, 3, 12, 6
    f = np.fft.rfftfreq(n, dt)
    s = 2j * np.pi * f
    fn = np.sort(rng.uniform(20.0, 300.0, n_modes))
    zeta = rng.uniform(0.01, 0.04, n_modes)
    poles = -zeta * 2 * np.pi * fn + 1j * 2 * np.pi * fn * np.sqrt(1 - zeta**2)
    residues = rng.normal(size=(n_modes, n_out, n_in)) + 1j * rng.normal(
        size=(n_modes, n_out, n_in)
    )
    H = sum(
        residues[r] / (s - poles[r])[:, None, None]
        + residues[r].conj() / (s - poles[r].conj())[:, None, None]
        for r in range(n_modes)
    )
    U = rng.normal(size=(f.size, n_in)) + 1j * rng.normal(size=(f.size, n_in))
    U[0] = U[-1] = 0.0
    x = np.fft.irfft(U, n, axis=0)
    y = np.fft.irfft(np.einsum("foi,fi->fo", H, U), n, axis=0)
    y += 0.01 * y.std() * rng.normal(size=y.shape)
    hann = Window.hann()

    def ours() -> tuple[np.ndarray, np.ndarray]:
        r = estimate_frf(
            x,
            y,
            dt_s=dt,
            segment_samples=length,
            excitation_window=hann,
            response_window=hann,
            remove_mean=True,  # as pyFRF (scipy's detrend='constant')
        )
        return np.asarray(r.frf.H), np.asarray(r.coherence)

    def theirs() -> tuple[np.ndarray, np.ndarray, float]:
        p = pyFRF.FRF(
            sampling_freq=round(1.0 / dt),
            exc=x.T[None],
            resp=y.T[None],
            window="hann",
            nperseg=length,
            noverlap=length // 2,
            fft_len=length,
            exc_type="f",
            resp_type="d",
        )
        return p.get_FRF(frf_estimator="H1"), p.get_coherence(), p.frf_norm

    t_ours, t_theirs = best_time(ours, repeat), best_time(theirs, repeat)
    (H_o, gamma), (H_p, gamma_p, norm) = ours(), theirs()
    H_p = np.moveaxis(H_p, -1, 0) / norm  # (n_f, n_out, n_in)
    band = np.all(gamma > 0.9, axis=1)
    band[0] = False
    rel = np.abs(H_o[band] - H_p[band]) / np.abs(H_p[band])
    # pyFRF's Hann is numpy's symmetric np.hanning, fusevib's the periodic (DFT-even) one:
    # with np.hanning substituted for fusevib's window the two agree to rounding.
    original = Window.samples

    def symmetric(self: Window, n_samples: int) -> np.ndarray:
        return np.hanning(n_samples) if self.kind is WindowKind.HANN else original(self, n_samples)

    with mock.patch.object(Window, "samples", symmetric):
        H_s, _ = ours()
    rel_s = np.abs(H_s[band] - H_p[band]) / np.abs(H_p[band])
    return [
        f"random, 2^17 samples, {n_in} in x {n_out} out, Hann Welch 2048 (127 averages)",
        f"{t_ours * 1e3:.1f}",
        f"{t_theirs * 1e3:.1f}",
        f"{t_theirs / t_ours:.2f}",
        f"{rel.max():.1e} ({band.sum()} of {band.size} bins); "
        f"{rel_s.max():.1e} with pyFRF's symmetric Hann",
        f"{np.abs(gamma[1:] - np.real(gamma_p).T[1:]).max():.1e}",
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="Runs per timing (best kept).")
    parser.add_argument("--record", action="store_true", help="Store the table for the report.")
    args = parser.parse_args(argv)
    header = [
        "case",
        "fusevib (ms)",
        "pyFRF (ms)",
        "ratio",
        "max rel. diff. of H1 where coherence > 0.9",
        "max abs. diff. of coherence",
    ]
    rows = [impact_case(args.repeat), random_case(args.repeat)]
    width = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
    for row in [header, *rows]:
        print(" | ".join(cell.ljust(w) for cell, w in zip(row, width, strict=True)))
    if args.record:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from _record import record

        record(
            "frf_estimate",
            "FRF estimation: fusevib estimate_frf against pyFRF, same data, one run",
            header,
            rows,
            notes=(
                f"Best of {args.repeat} runs each after a warm-up. pyFRF's H1 is divided by its "
                "frf_norm (the windows' amplitude-correction ratio, which fusevib does not "
                "apply) before comparing. pyFRF detrends each segment; fusevib's remove_mean "
                "does the same here. Case 2's remaining difference is the Hann window "
                "(symmetric in pyFRF, periodic in fusevib)."
            ),
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
