"""Thesis Chapter 4: deflection rebuilt from PVDF patches, the right way and the thesis's way.

Two of the thesis's cases against their closed forms (Euler-Bernoulli), then the studies of
:mod:`fusevib.report.chapter4_studies` (convergence with the patch count, the harmonic
cantilever, the FE wing under 750 N, the measurement chain on a step):

- the 1.651 m wing as a cantilever with 30 patches and a tip load (its Ch. 4 wing case; the
  wing's stiffness is fusevib's default section, since the thesis's Table 6 is not in its text);
- the clamped-clamped steel beam of Table 9 (2.5 m, 0.115 m square, 200 GPa) with 25 patches and
  5000 N at mid-span, ``w_max = P L^3 / (192 E I)``.

The patch voltages come from the exact slopes (the patch law); the deflection is rebuilt by
``curvature`` (fusevib) and by the thesis's Eqs. 4.6-4.7.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.io.aircraft_file import default_aircraft
from fusevib.io.tables import write_columns_csv
from fusevib.report import plots
from fusevib.report.chapter4_studies import (
    HARMONIC_BAND_HZ,
    HARMONIC_PATCHES,
    MODAL_MODES,
    SHAPE_HZ,
    STEEL_E_PA,
    STEEL_L_M,
    STEEL_SIDE_M,
    convergence_table,
    fe_wing_uniform_load,
    harmonic_cantilever,
    step_through_the_chain,
)
from fusevib.report.chapter4_studies import WING_LOAD_N as FE_WING_LOAD_N
from fusevib.report.chapter_result import ChapterResult, wing_thickness_m
from fusevib.sensing.piezo import PatchLayout, patch_voltages
from fusevib.sensing.reconstruction import Boundary, Method, ThesisCorrection, reconstruct

WING_LOAD_N = 750.0  # thesis Ch. 4 wing case
BEAM_LOAD_N = 5000.0  # thesis Table 9 case
#: Patches on the cantilever wing and on the clamped-clamped beam (thesis Ch. 4).
WING_PATCHES, BEAM_PATCHES = 30, 25
#: Largest error of a rebuilt deflection, relative to the largest true deflection, that the
#: report calls accurate (1).
ACCURATE_TOLERANCE = 1e-2
#: Largest error of the deflection change over the patch next to a clamp (its slope there),
#: relative to the largest true deflection, that counts as meeting the clamp (1).
CLAMP_TOLERANCE = 1e-2
#: Smallest fall of the thesis method's largest error, relative to its error without the
#: correction factor, that the report credits to the correction factor (1).
CORRECTION_GAIN = 0.1


def far_clamp_sentence(rebuilt_change: float, true_change: float) -> str:
    """Whether the thesis method meets the far clamp's zero slope.

    Parameters
    ----------
    rebuilt_change, true_change : float
        Change of the thesis method's and of the true deflection over the last patch, relative
        to the largest true deflection (1).
    """
    if abs(rebuilt_change - true_change) <= CLAMP_TOLERANCE:
        return "The thesis method meets the far clamp."
    return (
        "The thesis method does not meet the far clamp's zero slope: over the last patch its "
        f"deflection changes by {100 * abs(rebuilt_change):.0f} % of the largest, the closed "
        f"form's by {100 * abs(true_change):.1f} %."
    )


def correction_note(
    correction: ThesisCorrection, without: float, corrected: float, curvature: float
) -> str:
    """Note on the thesis's correction factor from the FE wing's largest errors (1).

    Parameters
    ----------
    correction : ThesisCorrection
        The correction as applied.
    without, corrected, curvature : float
        Largest error / largest FE deflection of the thesis method without and with the
        correction, and of fusevib's curvature method, from the same voltages.
    """
    references = correction.references
    sources = " or ".join(str(p) for p in sorted(set(references.values())))
    text = (
        f"The thesis's correction factor (Appendix B: from patch {min(references)} of "
        f"{max(references)} on, each slope gets the slope of patch {sources} added, divided by "
        "a factor its text has lost) is applied as transcribed, with divisor "
        f"{correction.divisor:g}. On the FE wing it "
    )
    if corrected > (1.0 - CORRECTION_GAIN) * without:
        text += (
            f"leaves the largest error at {100 * corrected:.3g} % "
            f"({100 * without:.3g} % without it)"
        )
    else:
        text += (
            f"brings the largest error from {100 * without:.3g} % down to {100 * corrected:.3g} %"
        )
    if curvature <= ACCURATE_TOLERANCE < corrected:
        return (
            text + f", while the same voltages give {100 * curvature:.3g} % by curvature: the "
            "equation, not the sensor, is wrong."
        )
    return text + "."


def harmonic_note(harmonic: dict[str, Any]) -> str:
    """Note on the harmonic cantilever from its metrics (coarse above ACCURATE_TOLERANCE)."""
    shape_error = harmonic["shape_298_hz_max_error_relative"]
    below = sum(f < SHAPE_HZ for f in harmonic["natural_frequencies_below_800_hz"])
    coarse = (
        " (coarse: curvature is second order in the patch length, and "
        f"{HARMONIC_PATCHES} patches are few for the curvature of mode {below})"
        if shape_error > ACCURATE_TOLERANCE
        else ""
    )
    return (
        "Harmonic cantilever, {:g}-{:g} Hz: ".format(*HARMONIC_BAND_HZ)
        + f"the tip admittance rebuilt from {HARMONIC_PATCHES} patches is within "
        f"{100 * harmonic['admittance_max_error_relative']:.2f} % of the peak of Eq. 4.9 across "
        f"the band; the {SHAPE_HZ:g} Hz shape within {100 * shape_error:.1f} %{coarse} and "
        f"{100 * harmonic['shape_298_hz_modal_method_max_error_relative']:.2g} % with the "
        f"beam's {MODAL_MODES} modes; the thesis method is off by "
        f"{100 * harmonic['shape_298_hz_thesis_method_max_error_relative']:.0f} %."
    )


def _case(
    result: ChapterResult,
    figures_dir: Path,
    stem: str,
    layout: PatchLayout,
    exact: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    boundary: Boundary,
    title: str,
    caption: Callable[[float, float], str],
) -> dict[str, float]:
    """Rebuild one closed-form case from its patch voltages and draw it.

    ``caption(rebuilt_change, true_change)`` makes the caption from the change of the thesis
    method's and of the true deflection over the last patch, relative to the largest deflection.
    """
    x = layout.boundaries
    fine = np.linspace(x[0], x[-1], 400)
    w, slope = exact(x)
    voltages = patch_voltages(slope[None, :], layout)
    ours = reconstruct(voltages, layout, boundary=boundary).deflection[0]
    thesis = reconstruct(voltages, layout, boundary=boundary, method=Method.THESIS).deflection[0]
    scale = float(np.max(np.abs(w)))
    # Linear theory: every curve scales with the load, so they are drawn relative to w_max.
    fig = plots.time_comparison(
        fine,
        [("closed form", exact(fine)[0], "-")],
        title=title,
        ylabel="w / max(w) of the closed form",
        scale=1.0 / scale,
        xlabel="x along the span (m)",
    )
    ax = fig.axes[0]
    ax.plot(
        x,
        ours / scale,
        "o",
        color=plots.PALETTE[1],
        markersize=4,
        label="fusevib: slope changes (curvature)",
    )
    ax.plot(
        x,
        thesis / scale,
        "x",
        color=plots.PALETTE[2],
        markersize=5,
        label="thesis Eqs. 4.6-4.7 as printed",
    )
    ax.legend(loc="best", fontsize="small")
    changes = [float((curve[-1] - curve[-2]) / scale) for curve in (thesis, w)]
    result.add_figure(figures_dir, f"{stem}.png", caption(*changes), fig)
    write_columns_csv(
        figures_dir / f"{stem}.csv",
        [
            "x_m",
            "w_closed_form_m",
            "w_fusevib_m",
            "w_thesis_method_m",
            "voltage_of_patch_ending_here_V",
        ],
        np.column_stack([x, w, ours, thesis, np.concatenate([[np.nan], voltages[0]])]),
    )
    return {
        "closed_form_max_deflection_m": scale,
        "fusevib_max_error_relative": float(np.max(np.abs(ours - w)) / scale),
        "thesis_method_max_error_relative": float(np.max(np.abs(thesis - w)) / scale),
    }


def run_chapter4(
    figures_dir: Path, *, quick: bool = False, progress: Callable[[str], None] = lambda _: None
) -> ChapterResult:
    """Run the Chapter 4 cases and write their figures and data into ``figures_dir``."""
    progress("chapter 4: PVDF patches and the rebuilt deflection")
    result = ChapterResult(metrics={}, comparison=[])
    wing = default_aircraft().wing
    L, EI = wing.semi_span, wing.section.EI_flap

    def cantilever(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        P = WING_LOAD_N
        return P * x**2 * (3 * L - x) / (6 * EI), P * x * (2 * L - x) / (2 * EI)

    result.metrics["wing_cantilever"] = _case(
        result,
        figures_dir,
        "ch4_wing_cantilever",
        PatchLayout.uniform(0.0, L, WING_PATCHES, h_b=wing_thickness_m(default_aircraft())),
        cantilever,
        Boundary.CANTILEVER,
        f"Wing, {L} m, {WING_PATCHES} patches, {WING_LOAD_N:.0f} N at the tip",
        lambda *_: (
            f"Deflection of the cantilever wing rebuilt from {WING_PATCHES} patches "
            "(thesis Figs. 45-47)."
        ),
    )
    Lb, b, h, E = STEEL_L_M, STEEL_SIDE_M, STEEL_SIDE_M, STEEL_E_PA  # thesis Table 9
    EIb = E * b * h**3 / 12

    def clamped(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        P = BEAM_LOAD_N
        left = np.minimum(x, Lb - x)
        w = P * left**2 * (3 * Lb - 4 * left) / (48 * EIb)
        slope = P * (6 * Lb * left - 12 * left**2) / (48 * EIb) * np.where(x <= Lb / 2, 1.0, -1.0)
        return w, slope

    result.metrics["clamped_clamped_beam"] = _case(
        result,
        figures_dir,
        "ch4_clamped_clamped_beam",
        PatchLayout.uniform(0.0, Lb, BEAM_PATCHES, h_b=h),
        clamped,
        Boundary.CLAMPED_CLAMPED,
        f"Steel beam (Table 9), clamped-clamped, {BEAM_PATCHES} patches, "
        f"{BEAM_LOAD_N:.0f} N at mid-span",
        lambda *changes: (
            "Deflection of the clamped-clamped steel beam rebuilt from "
            f"{BEAM_PATCHES} patches (thesis Fig. 42). {far_clamp_sentence(*changes)}"
        ),
    )
    studies(result, figures_dir, EI, quick=quick)
    wc, cc = result.metrics["wing_cantilever"], result.metrics["clamped_clamped_beam"]
    fe_errors = result.metrics["fe_wing_750n"]["max_error_relative"]
    result.notes[:0] = [
        "A uniform-electrode patch measures the change of slope over its length (thesis Eq. 4.3), "
        "not a slope: Eq. 4.6 reads it as a slope, and Eq. 4.7 then sums slope changes into the "
        "slope curve, not the deflection. On the cantilever wing its largest error is "
        f"{wc['thesis_method_max_error_relative'] * 100:.1f} % of the tip deflection against "
        f"{wc['fusevib_max_error_relative'] * 100:.3f} % for fusevib's reconstruction; on the "
        f"clamped-clamped beam {cc['thesis_method_max_error_relative'] * 100:.0f} % against "
        f"{cc['fusevib_max_error_relative'] * 100:.2f} %.",
        "Eq. 4.6 is not dimensionally consistent: h_s^2 (m^2) is added to h_s h_b h31 (V).",
        correction_note(
            ThesisCorrection(),
            fe_errors["thesis"],
            fe_errors["thesis_corrected"],
            fe_errors["curvature"],
        ),
        "Table 8 (the harmonic case's beam) is missing from the thesis's text; the Table 9 "
        "steel section as a cantilever stands in for it.",
    ]
    return result


def studies(result: ChapterResult, figures_dir: Path, EI: float, *, quick: bool) -> None:
    """Convergence table, harmonic cantilever, FE wing and high-pass cases into ``result``."""
    rows = convergence_table(EI)
    result.metrics["convergence"] = rows
    result.tables.append(
        (
            "Largest error of the rebuilt deflection / largest deflection, by patch count "
            f"(closed-form Euler-Bernoulli truth; modal: up to {MODAL_MODES} uniform-beam modes, "
            "at most half the patches)",
            ["case", "patches", "curvature (fusevib)", "modal", "thesis Eqs. 4.6-4.7"],
            [
                [
                    str(row["case"]),
                    int(row["patches"]),  # type: ignore[call-overload]
                    *(
                        f"{100 * row['error_relative'][m]:.3g} %"  # type: ignore[index]
                        for m in ("curvature", "modal", "thesis")
                    ),
                ]
                for row in rows
            ],
        )
    )
    result.metrics["harmonic_cantilever"] = harmonic_cantilever(figures_dir, result, quick=quick)
    result.metrics["fe_wing_750n"] = fe_wing_uniform_load(figures_dir, result)
    result.metrics["step_high_pass"] = step_through_the_chain(figures_dir, result)
    harmonic, wing = result.metrics["harmonic_cantilever"], result.metrics["fe_wing_750n"]
    errors = wing["max_error_relative"]
    result.notes.append(harmonic_note(harmonic))
    result.notes.append(
        f"FE wing, {FE_WING_LOAD_N:.0f} N uniform, {default_aircraft().wing.n_elements} patches: "
        "largest error "
        + ", ".join(
            f"{wing['method_labels'][key]} {100 * value:.3g} %" for key, value in errors.items()
        )
        + "."
    )
