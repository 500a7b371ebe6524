"""Beyond the thesis: a ground vibration test, from hammer hits to an updated aircraft model.

Three parts, each on its own data:

- **FRF and coherence** of pyFRF's five measured impact-hammer hits (H1 and H2 with a force
  window on the hammer and an exponential window on the response,
  :func:`fusevib.gvt.frf_estimate.estimate_frf`);
- **modal parameters** of pyuff's measured beam accelerances by pLSCF, with its stabilisation
  diagram (:func:`fusevib.gvt.extraction.extract_modes`);
- **model updating** of the default aircraft (its solid section as explicit beam properties)
  from a virtual test: the "true" aircraft has ``EI_flap`` +20 %, ``GJ`` -20 % and the top-face
  foundation stiffness +20 %, its modes are "measured" at vertical sensors on the wings'
  leading and trailing edges and on the fuselage with 1 % noise
  (:func:`fusevib.gvt.fe_modes.simulate_gvt`), and :func:`fusevib.gvt.updating.update_model`
  recovers the three from the nominal model; the MAC matrices before and after, and the same
  test with sensors on the wings' elastic axis only, where torsion is not identifiable.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from fusevib.gvt.extraction import ModalExtraction, extract_modes
from fusevib.gvt.fe_modes import simulate_gvt, wing_sensor_geometry
from fusevib.gvt.frf_estimate import EstimatedFrf, FrfEstimator, estimate_frf
from fusevib.gvt.stabilisation import plot_stabilisation
from fusevib.gvt.updating import UpdateResult, parameter_values, update_model, with_parameters
from fusevib.gvt.windows import Window
from fusevib.io.aircraft_file import default_aircraft
from fusevib.io.frf_file import read_frf
from fusevib.io.tables import write_columns_csv
from fusevib.report import plots
from fusevib.report.chapter_result import ChapterResult
from fusevib.structure.aircraft import AircraftConfig

#: The virtual test's "true" aircraft: each parameter's factor on the nominal value.
#: Measured data shipped with fusevib (see its ``SOURCE.txt``: pyFRF's hammer hits and pyuff's
#: beam FRFs, both MIT-licensed).
GVT_DATA = Path(__file__).resolve().parent / "data" / "gvt"

PERTURBATION = {
    "wing.section.EI_flap": 1.2,
    "wing.section.GJ": 0.8,
    "supports.top_face_stiffness": 1.2,
}
#: One standard deviation of the virtual test's noise, relative, and its seed.
NOISE, SEED = 0.01, 0
#: Windows of the hammer test: force window over the first 1 % of the record, exponential
#: window falling to 1 % at its end (pyFRF's showcase settings).
FORCE_FRACTION, EXPONENTIAL_END = 0.01, 0.01
#: Coherence above which an FRF estimate is called reliable.
GOOD_COHERENCE = 0.9
#: |H| below this fraction of its median over the band marks an anti-resonance.
ANTIRESONANCE = 0.1
#: The beam's fitted band (Hz).
BEAM_BAND_HZ = (10.0, 1000.0)


def nominal_aircraft(n_elements: int) -> AircraftConfig:
    """Return the default aircraft with its solid section as explicit properties (same numbers)."""
    config = default_aircraft()
    return dataclasses.replace(
        config, wing=dataclasses.replace(config.wing, n_elements=n_elements, solid=None)
    )


def run_gvt(
    figures_dir: Path,
    *,
    hits_path: Path | None = None,
    beam_path: Path | None = None,
    quick: bool = False,
    progress: Callable[[str], None] = lambda _: None,
) -> ChapterResult:
    """Estimate FRFs, extract the beam's modes, update the aircraft: figures, tables, notes.

    Parameters
    ----------
    figures_dir : Path
        Where the figures (PNG) go.
    hits_path : Path, optional
        ``impact_hits.npz``: arrays ``force`` and ``response`` (n_hits, n_samples), ``dt_s``;
        by default pyFRF's five measured hits, shipped in :data:`GVT_DATA`.
    beam_path : Path, optional
        ``beam_frf.uff``: the measured beam's FRFs (UFF 58); by default pyuff's, in
        :data:`GVT_DATA`.
    quick : bool, default False
        A 6-element wing (30 otherwise) for the updating.
    progress : callable, optional
        Called with a line per step.

    Returns
    -------
    ChapterResult
    """
    hits_path = GVT_DATA / "impact_hits.npz" if hits_path is None else hits_path
    beam_path = GVT_DATA / "beam_frf.uff" if beam_path is None else beam_path
    result = ChapterResult(metrics={}, comparison=[])
    progress("gvt: FRF and coherence of the hammer hits")
    with np.load(hits_path) as data:
        force, response, dt_s = data["force"], data["response"], float(data["dt_s"])
    force_window, response_window = (
        Window.force(FORCE_FRACTION),
        Window.exponential(EXPONENTIAL_END),
    )
    h1, h2 = (
        estimate_frf(
            list(force),
            list(response),
            dt_s=dt_s,
            estimator=estimator,
            excitation_window=force_window,
            response_window=response_window,
        )
        for estimator in (FrfEstimator.H1, FrfEstimator.H2)
    )
    hammer = _hammer(figures_dir, result, h1, h2)
    progress("gvt: modes of the measured beam")
    extraction = extract_modes(
        read_frf(beam_path), fmin_hz=BEAM_BAND_HZ[0], fmax_hz=BEAM_BAND_HZ[1]
    )
    beam = _beam(figures_dir, result, extraction)
    progress("gvt: updating the aircraft from a virtual test")
    start = nominal_aircraft(6 if quick else default_aircraft().wing.n_elements)
    factors = list(PERTURBATION.values())
    names = list(PERTURBATION)
    truth = with_parameters(
        start,
        {n: v * f for n, v, f in zip(names, parameter_values(start, names), factors, strict=True)},
    )
    geometry, labels = wing_sensor_geometry(start)
    test = simulate_gvt(truth, geometry, labels, noise=NOISE, seed=SEED)
    updated = update_model(start, test, geometry, names)
    axis_geometry, axis_labels = wing_sensor_geometry(
        start, chord_fractions=(0.0,), fuselage_points=False
    )
    axis_test = simulate_gvt(truth, axis_geometry, axis_labels, noise=NOISE, seed=SEED)
    axis = update_model(start, axis_test, axis_geometry, names[:2])
    updating = _updating(figures_dir, result, updated, parameter_values(truth, names))
    updating["elastic_axis_only"] = {
        "parameters": list(axis.parameters),
        "identifiable": [bool(v) for v in axis.identifiable],
        "singular_values": [float(v) for v in axis.singular_values],
        "verdict": axis.verdict,
        "n_test_modes": axis_test.n_modes,
    }
    updating["n_elements"] = start.wing.n_elements
    updating["n_sensors"] = len(labels)
    updating["n_test_modes"] = test.n_modes
    result.metrics = {"hammer": hammer, "beam": beam, "updating": updating}
    result.notes.extend(notes(result.metrics))
    return result


def _hammer(figures_dir: Path, result: ChapterResult, h1: EstimatedFrf, h2: EstimatedFrf) -> Any:
    f = np.asarray(h1.frf.frequencies_hz, dtype=float)
    H1 = np.abs(np.asarray(h1.frf.H)[:, 0, 0])
    H2 = np.abs(np.asarray(h2.frf.H)[:, 0, 0])
    coherence = np.asarray(h1.coherence, dtype=float)[:, 0]
    shown = f > 0.0  # DC left out: the log axis, and no information on a structure
    bad = np.flatnonzero(shown & (coherence < GOOD_COHERENCE))
    fig = Figure(figsize=(8.0, 5.2), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.semilogy(f[shown], H1[shown], color=plots.PALETTE[0], label="H1")
    top.semilogy(f[shown], H2[shown], "--", color=plots.PALETTE[1], label="H2")
    top.set_ylabel("|H| (units not stated)")
    top.legend(fontsize=8)
    top.grid(True, which="both", alpha=0.3)
    bottom.plot(f[shown], coherence[shown], color=plots.PALETTE[2])
    bottom.axhline(GOOD_COHERENCE, color="0.5", linewidth=0.8)
    bottom.set_ylabel("coherence")
    bottom.set_xlabel("frequency (Hz)")
    bottom.set_ylim(0.0, 1.05)
    bottom.grid(True, alpha=0.3)
    result.add_figure(
        figures_dir,
        "gvt_hammer_frf.png",
        f"FRF of pyFRF's {h1.n_averages} measured hammer hits, H1 and H2 (force window "
        f"{100 * FORCE_FRACTION:g} % of the record, exponential window to "
        f"{100 * EXPONENTIAL_END:g} %), and the coherence (grey: {GOOD_COHERENCE:g}).",
        fig,
    )
    write_columns_csv(
        figures_dir / "gvt_hammer_frf.csv",
        ("frequency_hz", "abs_h1", "abs_h2", "coherence"),
        np.column_stack([f, H1, H2, coherence]),
    )
    first = int(bad[0]) if bad.shape[0] else None
    return {
        "n_averages": h1.n_averages,
        "dt_s": h1.dt_s,
        "resolution_hz": float(f[1] - f[0]),
        "band_hz": [float(f[shown][0]), float(f[-1])],
        "good_coherence": GOOD_COHERENCE,
        "fraction_good": float(np.mean(coherence[shown] >= GOOD_COHERENCE)),
        "mean_coherence": float(np.mean(coherence[shown])),
        "first_below_hz": None if first is None else float(f[first]),
        # |H1| there against its median over the band: a dip (anti-resonance) reads << 1.
        "h_at_first_below_over_median": None
        if first is None
        else float(H1[first] / np.median(H1[shown])),
        "max_h2_over_h1": float(np.max(H2[shown] / H1[shown])),
    }


def _beam(figures_dir: Path, result: ChapterResult, extraction: ModalExtraction) -> Any:
    modes = extraction.modes
    diagram = extraction.stabilisation
    selected = set(diagram.selected)
    rows = [
        [
            order,
            abs(pole) / (2.0 * np.pi),
            -pole.real / abs(pole),
            float(diagram.stable_frequency[i][j]),
            float(diagram.stable_damping[i][j]),
            float(diagram.stable_mac[i][j]),
            float((i, j) in selected),
        ]
        for i, order in enumerate(diagram.orders)
        for j, pole in enumerate(diagram.poles[i])
    ]
    write_columns_csv(
        figures_dir / "gvt_stabilisation.csv",
        (
            "model_order",
            "natural_frequency_hz",
            "damping_ratio",
            "stable_frequency",
            "stable_damping",
            "stable_mac",
            "selected",
        ),
        np.array(rows, dtype=float).reshape(-1, 7),
    )
    result.add_figure(
        figures_dir,
        "gvt_stabilisation.png",
        f"Stabilisation diagram of pyuff's measured beam accelerances "
        f"({BEAM_BAND_HZ[0]:g}-{BEAM_BAND_HZ[1]:g} Hz) by pLSCF; ringed: the "
        f"{modes.n_modes} modes selected.",
        plot_stabilisation(extraction.stabilisation),
    )
    result.tables.append(
        (
            "Modes of the measured beam by pLSCF",
            ["mode", "natural frequency (Hz)", "damping ratio (%)"],
            [
                [str(k + 1), f"{f:.2f}", f"{100 * z:.3f}"]
                for k, (f, z) in enumerate(
                    zip(modes.natural_frequencies_hz, modes.damping_ratios, strict=True)
                )
            ],
        )
    )
    return {
        "method": extraction.method.value,
        "band_hz": list(BEAM_BAND_HZ),
        "natural_frequencies_hz": [float(v) for v in modes.natural_frequencies_hz],
        "damping_ratios": [float(v) for v in modes.damping_ratios],
    }


def _updating(
    figures_dir: Path, result: ChapterResult, updated: UpdateResult, true_values: np.ndarray
) -> dict[str, Any]:
    fig = Figure(figsize=(11.0, 3.9), layout="constrained")
    axes = fig.subplots(1, 3)
    n_test = updated.before.mac_matrix.shape[0]
    for ax, pairing, title in (
        (axes[0], updated.before, "MAC, nominal model"),
        (axes[1], updated.after, "MAC, updated model"),
    ):
        image = ax.imshow(pairing.mac_matrix, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
        ax.set_title(title)
        ax.set_xlabel("model mode")
        ax.set_ylabel("test mode")
        ax.set_yticks(range(n_test), [str(k + 1) for k in range(n_test)], fontsize=6)
    fig.colorbar(image, ax=axes[1], shrink=0.8)
    x = np.arange(updated.frequency_errors_before.shape[0]) + 1
    axes[2].bar(x - 0.2, 100 * updated.frequency_errors_before, 0.4, label="nominal")
    axes[2].bar(x + 0.2, 100 * updated.frequency_errors_after, 0.4, label="updated")
    axes[2].set_xlabel("paired test mode")
    axes[2].set_ylabel("frequency error (%)")
    axes[2].legend(fontsize=8)
    axes[2].grid(True, alpha=0.3)
    write_columns_csv(
        figures_dir / "gvt_updating.csv",
        ("paired_test_mode", "frequency_error_nominal_percent", "frequency_error_updated_percent"),
        np.column_stack(
            [x, 100 * updated.frequency_errors_before, 100 * updated.frequency_errors_after]
        ),
    )
    result.add_figure(
        figures_dir,
        "gvt_updating.png",
        "Model updating from a virtual GVT of the aircraft (1 % noise): MAC of every test mode "
        "with every model mode (rigid-body and unseen modes included) before and after, and "
        "the paired modes' frequency errors.",
        fig,
    )
    errors = updated.updated_values / true_values - 1.0
    rows = [
        [
            name,
            f"{start:.6g}",
            f"{true:.6g}",
            f"{value:.6g}",
            f"{100 * error:+.2f}",
            f"{100 * sigma:.2f}",
        ]
        for name, start, true, value, error, sigma in zip(
            updated.parameters,
            updated.start_values,
            true_values,
            updated.updated_values,
            errors,
            updated.relative_sigma,
            strict=True,
        )
    ]
    result.tables.append(
        (
            "Model updating: start, true and updated values (SI units), error and 1-sigma",
            ["parameter", "start", "true", "updated", "error %", "1-sigma %"],
            rows,
        )
    )
    return {
        "parameters": list(updated.parameters),
        "factors": [PERTURBATION[n] for n in updated.parameters],
        "noise": NOISE,
        "seed": SEED,
        "start": [float(v) for v in updated.start_values],
        "true": [float(v) for v in true_values],
        "updated": [float(v) for v in updated.updated_values],
        "error_percent": [float(100 * e) for e in errors],
        "sigma_percent": [float(100 * s) for s in updated.relative_sigma],
        "singular_values": [float(v) for v in updated.singular_values],
        "verdict": updated.verdict,
        "rms_frequency_error_before": float(np.sqrt(np.mean(updated.frequency_errors_before**2))),
        "rms_frequency_error_after": float(np.sqrt(np.mean(updated.frequency_errors_after**2))),
        "min_mac_before": float(updated.mac_before.min()),
        "min_mac_after": float(updated.mac_after.min()),
    }


def notes(metrics: dict[str, Any]) -> list[str]:
    """Write the section's notes, every number from ``metrics``."""
    hammer, beam, upd = metrics["hammer"], metrics["beam"], metrics["updating"]
    listing = ", ".join(
        f"{f:.1f} Hz ({100 * z:.3f} %)"
        for f, z in zip(beam["natural_frequencies_hz"], beam["damping_ratios"], strict=True)
    )
    recovered = ", ".join(
        f"{name.rsplit('.', 1)[1]} {100 * (factor - 1):+.0f} % recovered to {error:+.2f} % "
        f"(1-sigma {sigma:.2f} %)"
        for name, factor, error, sigma in zip(
            upd["parameters"],
            upd["factors"],
            upd["error_percent"],
            upd["sigma_percent"],
            strict=True,
        )
    )
    axis = upd["elastic_axis_only"]
    first, dip = hammer["first_below_hz"], hammer["h_at_first_below_over_median"]
    where = ""
    if first is not None:
        where = f"; it first falls below at {first:g} Hz, where |H1| is {dip:.3g} times its median"
        if dip < ANTIRESONANCE:
            where += " (an anti-resonance: little response above the noise)"
    return [
        f"Hammer test: {hammer['n_averages']} hits averaged at {hammer['resolution_hz']:g} Hz "
        f"resolution; from {hammer['band_hz'][0]:g} to {hammer['band_hz'][1]:g} Hz the "
        f"coherence is at least {hammer['good_coherence']:g} in "
        f"{100 * hammer['fraction_good']:.1f} % of the bins (mean {hammer['mean_coherence']:.4f})"
        f"{where}. H2 exceeds H1 by at most a factor {hammer['max_h2_over_h1']:.3g} (for one "
        "input H2 / H1 is 1 / coherence).",
        f"Measured beam, pLSCF in {beam['band_hz'][0]:g}-{beam['band_hz'][1]:g} Hz: "
        f"{len(beam['natural_frequencies_hz'])} modes, {listing} (damping ratio in brackets).",
        f"Model updating ({upd['n_elements']} elements a wing, {upd['n_sensors']} vertical "
        f"sensors, {upd['n_test_modes']} test modes with {100 * upd['noise']:g} % noise, seed "
        f"{upd['seed']}): {recovered}. RMS frequency error {100 * upd['rms_frequency_error_before']:.2f} % "
        f"before, {100 * upd['rms_frequency_error_after']:.2f} % after; smallest MAC of a pair "
        f"{upd['min_mac_before']:.4f} before, {upd['min_mac_after']:.4f} after; relative "
        f"singular values {', '.join(f'{s:.3g}' for s in upd['singular_values'])}: "
        f"{upd['verdict']}.",
        f"The same test with vertical sensors on the wings' elastic axis only "
        f"({axis['n_test_modes']} modes seen; relative singular values "
        f"{', '.join(f'{s:.3g}' for s in axis['singular_values'])}): {axis['verdict']}; "
        "the updating returns no value for it.",
    ]
