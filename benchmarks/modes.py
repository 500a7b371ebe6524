"""Modal-parameter benchmark: the measured beam by pLSCF, the subspace route and sdypy-EMA.

Data: ``src/fusevib/report/data/gvt/beam_frf.uff`` (pyuff's measured beam accelerances: response node 1,
roving hammer at nodes 1-3, 0-1000 Hz in 1 Hz steps). Band 10-1000 Hz for every method.

* fusevib pLSCF: ``extract_modes(frf, method=ModalMethod.LSCF, fmin_hz=10)`` with its
  defaults (orders 1-40, automatic selection from the stabilisation diagram).
* fusevib subspace: the same with ``ModalMethod.SUBSPACE`` (states 2-50).
* sdypy-EMA (``sdypy.EMA.Model``, its LSCF, polynomial orders up to 60 as in its examples),
  ``select_closest_poles`` at the peak-picked frequencies (it needs them; fusevib does not),
  then ``get_constants`` (LSFD).

"peak" is the frequency of each local maximum of ``sum |H|`` (prominence a factor e), the
independent reference; the FRF's 1 Hz bins bound its resolution. Times are the best of three
runs of each whole call (poles, selection, shapes), on one thread per process
(``OPENBLAS_NUM_THREADS=1`` is set before numpy loads). MAC is between each method's shapes
and fusevib pLSCF's, per mode.

Run::

    python benchmarks/modes.py            # prints the table
    python benchmarks/modes.py --record   # and stores it under the key "modes"
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import contextlib
import io
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import scipy.signal

from fusevib.analysis.frequency import FrfQuantity
from fusevib.gvt.extraction import ModalMethod, extract_modes
from fusevib.gvt.modeset import mac
from fusevib.io.frf_file import read_frf
from fusevib.report.gvt import GVT_DATA

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _record import record

BEAM = GVT_DATA / "beam_frf.uff"
FMIN_HZ, FMAX_HZ = 10.0, 1000.0
SDYPY_ORDER = 60


def best_time(call: Callable[[], Any], repeats: int = 3) -> tuple[float, Any]:
    """Best wall time (s) of ``repeats`` calls, and the last call's result."""
    best, result = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    """Run the three methods on the beam and print (or record) the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", action="store_true", help="store under the key 'modes'")
    args = parser.parse_args()

    frf = read_frf(BEAM)
    f = np.asarray(frf.frequencies_hz)
    total = np.log(np.abs(frf.H).sum(axis=(1, 2)))
    peaks = f[scipy.signal.find_peaks(total, prominence=1.0)[0]]

    def fusevib(method: ModalMethod) -> Callable[[], Any]:
        return lambda: (
            extract_modes(
                frf,
                method=method,
                fmin_hz=FMIN_HZ,
                fmax_hz=FMAX_HZ,
                quantity=FrfQuantity.ACCELERANCE,
            ).modes
        )

    t_lscf, lscf = best_time(fusevib(ModalMethod.LSCF))
    t_sub, sub = best_time(fusevib(ModalMethod.SUBSPACE))

    def sdypy() -> Any:
        from sdypy import EMA

        model = EMA.Model(
            frf=np.asarray(frf.H)[:, 0, :].T,
            freq=f,
            lower=FMIN_HZ,
            upper=FMAX_HZ,
            pol_order_high=SDYPY_ORDER,
            frf_form="accelerance",
        )
        with contextlib.redirect_stderr(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model.get_poles(method="lscf", show_progress=False)
            model.select_closest_poles(list(peaks))
            model.get_constants(whose_poles="own", FRF_ind="all")
        return model

    t_sd, sd = best_time(sdypy)
    sd_shapes = np.asarray(sd.A)  # (n_locations = hammer points, n_modes)

    header = [
        "mode",
        "peak (Hz)",
        "pLSCF f (Hz)",
        "pLSCF zeta (%)",
        "subspace f (Hz)",
        "subspace zeta (%)",
        "sdypy-EMA f (Hz)",
        "sdypy-EMA zeta (%)",
        "MAC subspace",
        "MAC sdypy-EMA",
    ]
    rows = []

    def nearest(values: np.ndarray, target: float) -> int:
        return int(np.argmin(np.abs(values - target)))

    for k, peak in enumerate(peaks):
        i = nearest(lscf.natural_frequencies_hz, peak)
        j = nearest(sub.natural_frequencies_hz, peak)
        s = nearest(np.asarray(sd.nat_freq), peak)
        rows.append(
            [
                str(k + 1),
                f"{peak:.0f}",
                f"{lscf.natural_frequencies_hz[i]:.3f}",
                f"{100 * lscf.damping_ratios[i]:.4f}",
                f"{sub.natural_frequencies_hz[j]:.3f}",
                f"{100 * sub.damping_ratios[j]:.4f}",
                f"{sd.nat_freq[s]:.3f}",
                f"{100 * sd.nat_xi[s]:.4f}",
                f"{mac(sub.mode_shapes[:, j], lscf.mode_shapes[:, i])[0, 0]:.4f}",
                f"{mac(sd_shapes[:, s], lscf.mode_shapes[:, i])[0, 0]:.4f}",
            ]
        )
    rows.append(
        [
            "time (s)",
            "",
            f"{t_lscf:.2f}",
            "",
            f"{t_sub:.2f}",
            "",
            f"{t_sd:.2f}",
            "",
            "",
            "",
        ]
    )
    counts = (
        f"modes found: pLSCF {lscf.n_modes}, subspace {sub.n_modes}, sdypy-EMA {len(sd.nat_freq)}"
    )
    notes = (
        f"Measured beam (pyuff), {FMIN_HZ:g}-{FMAX_HZ:g} Hz, 1 Hz bins. {counts}. fusevib picks "
        "the modes itself from its stabilisation diagram; sdypy-EMA is given the peak-picked "
        f"frequencies. sdypy-EMA LSCF up to order {SDYPY_ORDER}. Best of 3 runs, one thread; "
        f"1-minute load average {os.getloadavg()[0]:.1f} at the end of the run."
    )
    widths = [max(len(str(r[c])) for r in [header, *rows]) for c in range(len(header))]
    for row in [header, *rows]:
        print("  ".join(str(v).rjust(w) for v, w in zip(row, widths, strict=True)))
    print(notes)
    if args.record:
        record(
            "modes",
            "Measured beam: modes by fusevib pLSCF, fusevib subspace and sdypy-EMA",
            header,
            rows,
            notes,
        )


if __name__ == "__main__":
    main()
