"""Beyond the thesis: the turbulence fusevib generates, against the MIL-F-8785C spectra."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import scipy.signal

from fusevib.io.aircraft_file import default_aircraft
from fusevib.io.tables import write_columns_csv
from fusevib.loads.turbulence import Severity, SpectrumModel, generate, low_altitude_field, spectrum
from fusevib.report import plots
from fusevib.report.chapter_result import ChapterResult

ALTITUDE_M, AIRSPEED_M_S, SEED = 100.0, 25.0, 8785
#: Severity of the turbulence realised.
SEVERITY = Severity.MODERATE


def run_disturbances(
    figures_dir: Path, *, quick: bool = False, progress: Callable[[str], None] = lambda _: None
) -> ChapterResult:
    """Dryden and von Karman realisations: Welch spectra against the analytic ones."""
    progress("disturbances: turbulence spectra")
    result = ChapterResult(metrics={}, comparison=[])
    span = 2 * default_aircraft().wing.semi_span
    dt = 0.005
    duration = 400.0 if quick else 2000.0
    for model in SpectrumModel:
        field = low_altitude_field(ALTITUDE_M, AIRSPEED_M_S, SEVERITY, wingspan_m=span, model=model)
        record = generate(field, duration_s=duration, dt=dt, seed=SEED)
        f, psd_w = scipy.signal.welch(record.channel("w"), fs=1 / dt, nperseg=2**13)
        _, psd_u = scipy.signal.welch(record.channel("u"), fs=1 / dt, nperseg=2**13)
        band = (f >= 0.05) & (f <= 40.0)
        stem = f"turbulence_{model.value}"
        fig = plots.spectra(
            f[band],
            [
                ("u, generated (Welch)", psd_u[band], "-"),
                ("u, MIL-F-8785C", spectrum(field, "u", f[band]), "--"),
                ("w, generated (Welch)", psd_w[band], "-"),
                ("w, MIL-F-8785C", spectrum(field, "w", f[band]), "--"),
            ],
            title=f"{model.value} turbulence, {SEVERITY.value}, {ALTITUDE_M:.0f} m, "
            f"{AIRSPEED_M_S:.0f} m/s",
            ylabel="PSD ((m/s)^2/Hz)",
        )
        result.add_figure(
            figures_dir,
            f"{stem}.png",
            f"{model.value.capitalize()} turbulence: spectra of a seeded {duration:.0f} s realisation "
            "against the analytic ones.",
            fig,
        )
        write_columns_csv(
            figures_dir / f"{stem}.csv",
            ["frequency_hz", "psd_u_welch", "psd_u_analytic", "psd_w_welch", "psd_w_analytic"],
            np.column_stack(
                [
                    f[band],
                    psd_u[band],
                    spectrum(field, "u", f[band]),
                    psd_w[band],
                    spectrum(field, "w", f[band]),
                ]
            ),
        )
        # Intensities from a long coarse record: the sampling error of sigma is about
        # sqrt(L / (V T)), 3 % for T = 20,000 s here (the spectra record is too short for that).
        long_duration = 20000.0 if quick else 40000.0
        long_record = generate(field, duration_s=long_duration, dt=0.05, seed=SEED + 1)
        sigma = long_record.values.std(axis=0)
        result.metrics[model.value] = {
            "sigma_u_w_m_s": [field.sigma_u, field.sigma_w],
            "sample_sigma_u_w_m_s": [float(sigma[0]), float(sigma[2])],
            "length_u_w_m": [field.length_u, field.length_w],
            "spectra_duration_s": duration,
            "intensity_duration_s": long_duration,
            "seed": SEED,
        }
    return result
