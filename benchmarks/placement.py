"""Sensor placement benchmark: held-out fit against the number of patches, chosen vs uniform.

The default flight (the default aircraft, 40 modes, 30 patches per wing: 60 candidates, the
thesis's measurement chain with 40 dB of noise) flies moderate Dryden turbulence at 25 m/s:
four 20 s training flights and two held-out ones at 200 Hz (``Flight.fly_many``). For k = 4,
8, 16, 30 and 60 patches the fuselage's heave, roll and pitch (``z``, ``rx``, ``ry``: what
the turbulence's ``w`` and ``p`` excite) are predicted from the chosen patches' recorded
voltages by a least-squares FIR predictor (:func:`fusevib.sensing.placement.held_out_fit`,
``LAGS`` samples of each patch, fitted on the training flights), and scored by the NRMSE fit
(%) on the held-out flights, averaged over the three DOF, for

- **uniform**: k patches evenly spread over the 60 (:func:`~fusevib.sensing.placement.uniform_layout`;
  candidates 0..29 are the right wing root to tip, 30..59 the left);
- **QR**: QR column pivoting on the sensitivity (:func:`~fusevib.sensing.placement.qr_placement`):
  each patch's voltage per unit modal displacement of the 40 modes, each mode's column
  weighted by its share of the three DOF (the norm of that mode's column of the fuselage
  rows of ``C``, each DOF divided by its training rms) and by the mode's rms in the training
  flights estimated from the voltages (least squares);
- **greedy**: forward selection on the held-out fit itself (an upper reference: it chooses
  on the data it is scored on), up to 30 patches.

Run: ``python benchmarks/placement.py [--quick] [--record]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fusevib.core.fuselage import FUSELAGE_DOFS
from fusevib.io.aircraft_file import default_aircraft
from fusevib.loads.disturbance import Turbulence
from fusevib.scenario import Flight
from fusevib.sensing.placement import greedy_placement, held_out_fit, qr_placement, uniform_layout

DT_S, DURATION_S, LAGS = 0.005, 20.0, 2
DOFS = ("z", "rx", "ry")
COUNTS = (4, 8, 16, 30, 60)


def flights(flight: Flight, seeds: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Recorded voltages (n, 60) and the three DOF (n, 3) of the flights, end to end."""
    records = flight.fly_many(
        [Turbulence()] * len(seeds), duration_s=DURATION_S, dt=DT_S, seeds=seeds
    )
    X = np.vstack([r.sensors.values for r in records])
    Y = np.vstack([r.fuselage.select(list(DOFS)).values for r in records])
    return X, Y


def sensitivity(flight: Flight, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Patch voltage per unit modal displacement, columns weighted as the docstring says."""
    C = flight.system.C
    n_modes = flight.n_modes
    rows = [FUSELAGE_DOFS.index(d) for d in DOFS]  # the system's first six outputs
    fuselage = C[rows, :n_modes] / Y.std(axis=0)[:, None]
    voltages = C[6:, :n_modes]  # (60, modes)
    modal = np.linalg.lstsq(voltages, X.T, rcond=None)[0]  # (modes, n): q from the voltages
    weight = np.linalg.norm(fuselage, axis=0) * modal.std(axis=1)
    return voltages * weight[None, :]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter flights, k up to 16")
    parser.add_argument("--record", action="store_true", help="store the table for the report")
    args = parser.parse_args()
    global DURATION_S
    if args.quick:
        DURATION_S = 5.0
    counts = COUNTS[:3] if args.quick else COUNTS
    flight = Flight(default_aircraft())
    start = time.perf_counter()
    Xa, Ya = flights(flight, [1, 2, 3, 4])
    Xb, Yb = flights(flight, [101, 102])
    flying = time.perf_counter() - start
    score = held_out_fit(Xa, Ya, Xb, Yb, lags=LAGS)
    S = sensitivity(flight, Xa, Ya)
    names = flight.sensor_names
    greedy_k = min(30, max(counts))
    start = time.perf_counter()
    greedy = greedy_placement(score, len(names), greedy_k, names=names)
    greedy_seconds = time.perf_counter() - start
    qr = qr_placement(S, max(counts), names=names)
    print(f"{'k':>4}{'uniform (%)':>13}{'QR (%)':>9}{'greedy (%)':>12}  QR layout")
    rows = []
    for k in counts:
        uniform = score(list(uniform_layout(len(names), k)))
        chosen = score(list(qr.indices[:k]))
        best = greedy.criterion[k - 1] if k <= greedy_k else float("nan")
        layout = " ".join(sorted(qr.names[:k], key=lambda n: (n[2], int(n[3:]))))
        best_text = "-" if np.isnan(best) else f"{best:.1f}"
        print(f"{k:>4}{uniform:>13.1f}{chosen:>9.1f}{best_text:>12}  {layout}")
        rows.append([str(k), f"{uniform:.1f}", f"{chosen:.1f}", best_text, layout])
    notes = (
        f"Flights: 4 training and 2 held-out, {DURATION_S:g} s at {1 / DT_S:g} Hz each, "
        f"flown in {flying:.1f} s by Flight.fly_many; FIR least squares with {LAGS} lags per "
        f"patch; greedy took {greedy_seconds:.1f} s up to k = {greedy_k}; greedy's first "
        f"choices: {' '.join(greedy.names[:8])}."
    )
    print(notes)
    if args.record:
        from _record import record

        record(
            "placement",
            "Sensor placement: held-out fit (%) of the fuselage's z, rx, ry from k of the 60 "
            "patches, uniform vs QR-pivoted vs greedy layouts",
            ["k", "uniform fit (%)", "QR fit (%)", "greedy fit (%)", "QR layout"],
            rows,
            notes,
        )


if __name__ == "__main__":
    main()
