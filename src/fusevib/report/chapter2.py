"""Thesis Chapter 2: the 3-DOF wing-fuselage-wing lumped model, reproduced and corrected.

:func:`run_chapter2` computes every Chapter 2 number fusevib reproduces, writes the figures
and the data behind them into a directory, and returns the metrics and comparison rows.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.analysis.frequency import frf_full
from fusevib.analysis.modal import characteristic_polynomial, modal_analysis
from fusevib.analysis.state_space import structural_state_space
from fusevib.analysis.superposition import closed_form_response
from fusevib.analysis.transient import Hold, simulate
from fusevib.io.tables import write_columns_csv
from fusevib.loads.deterministic import SineLoad
from fusevib.presets import SineReading, thesis_3dof
from fusevib.report import plots
from fusevib.report import thesis_values as thesis
from fusevib.report.chapter2_identification import (
    ROUNDING_TOLERANCE,
    ZERO_TOLERANCE,
    frequency_response_section,
    identification_section,
    percent_text,
    rounding_note,
    shapes_agree,
    within_rounding,
)
from fusevib.report.chapter_result import ChapterResult, comparison_row

#: Decay rates zeta*omega of the thesis's Eq. 2.17, as printed (1/s).
EQ_2_17_DECAY_RATES = (0.6909, 2.3310, 2.3994)


def ansys_note(relative_differences: Sequence[float]) -> str:
    """Note of the Table 3 ANSYS rows from their relative differences (1)."""
    worst = 100 * max(abs(r) for r in relative_differences)
    if worst <= 100 * ROUNDING_TOLERANCE:
        return f"the thesis's ANSYS model agrees with its own lumped model to {worst:.2g} %"
    return f"the thesis's ANSYS model differs from its own lumped model by up to {worst:.1f} %"


def shape_text(shape: Sequence[float] | np.ndarray) -> str:
    """Format a mode shape as ``[1, 2.478, 1]``: three decimals, trailing zeros dropped."""

    def one(value: float) -> str:
        if abs(value) <= ZERO_TOLERANCE:
            return "0"
        return f"{value:.3f}".rstrip("0").rstrip(".")

    return "[" + ", ".join(one(v) for v in shape) + "]"


def mode_shape_note(printed: Sequence[float], ours: np.ndarray, matrix_agrees: bool) -> str:
    """Note of an Eq. 2.7 row: the printed shape against fusevib's, both scaled to ``x1 = 1``."""
    if shapes_agree(np.asarray(printed), ours):
        at_rest = abs(ours[1]) <= ZERO_TOLERANCE * float(np.max(np.abs(ours)))
        return f"Eq. 2.7's {shape_text(printed)} agrees" + (
            ": the fuselage is at rest in this mode" if at_rest else ""
        )
    matrix = "right" if matrix_agrees else "wrong too"
    return (
        f"Eq. 2.7 is wrong for this mode ({shape_text(printed)} is not a mode; the solution of "
        f"(K - w^2 M) x = 0 is {shape_text(ours)}); its mass-normalised matrix is {matrix}"
    )


def damping_note(eq_2_17: np.ndarray, eq_2_19: np.ndarray, model: np.ndarray) -> str:
    """Which damping ratios Eqs. 2.17 and 2.19-2.21 imply, against the model's."""
    rates = ", ".join(f"{r:.4f}" for r in EQ_2_17_DECAY_RATES)
    against = "" if shapes_agree(eq_2_17, model) else f", not {percent_text(model)}"
    return (
        f"Eq. 2.17 uses {rates} ({percent_text(eq_2_17)} damping{against}); "
        f"Eqs. 2.19-2.21 use {percent_text(eq_2_19)}"
    )


def damped_frequency_note(mode: int, printed: float, damped: float, undamped: float) -> str:
    """Note of a damped-frequency row: rounding, the undamped frequency, or a difference."""
    if abs(printed - undamped) < abs(printed - damped) and within_rounding(undamped, printed):
        return f"the thesis uses the undamped {undamped:.2f} rad/s for mode {mode}"
    return rounding_note(printed, damped)


def _fuselage_time_case(
    result: ChapterResult,
    stem: Path,
    t: np.ndarray,
    *,
    closed: np.ndarray,
    simulated: np.ndarray,
    simulated_label: str,
    printed: np.ndarray,
    printed_label: str,
    title: str,
    caption: str,
) -> tuple[float, float]:
    """Plot and save one fuselage time response; return the relative gaps to the closed form.

    Returns ``(max|simulated - closed| / max|closed|, max|printed - closed| / max|closed|)``.
    """
    scale = float(np.max(np.abs(closed)))
    fig = plots.time_comparison(
        t,
        [
            ("fusevib closed form (modal superposition)", closed, "-"),
            (simulated_label, simulated, "--"),
            (f"{printed_label} as printed", printed, ":"),
        ],
        title=title,
        ylabel="x2 (mm)",
        scale=1e3,
    )
    png = stem.with_suffix(".png")
    result.add_figure(png.parent, png.name, caption, fig)
    tag = printed_label.replace("thesis Eq. ", "x2_thesis_eq_").replace(".", "_")
    write_columns_csv(
        stem.with_suffix(".csv"),
        ["time", "x2_closed_form", "x2_state_space", tag],
        np.column_stack([t, closed, simulated, printed]),
    )
    return (
        float(np.max(np.abs(simulated - closed)) / scale),
        float(np.max(np.abs(printed - closed)) / scale),
    )


def run_chapter2(
    figures_dir: Path, *, quick: bool = False, progress: Callable[[str], None] = lambda _: None
) -> ChapterResult:
    """Run Chapter 2 and write its figures and data (PNG + CSV) into ``figures_dir``."""
    preset = thesis_3dof()
    model = preset.model
    modal = modal_analysis(model)
    rows: list[dict[str, Any]] = []
    result = ChapterResult(metrics={}, comparison=rows)

    # --- Modal analysis (Table 3, Eqs. 2.5 and 2.7) ---------------------------------------
    progress("chapter 2: modal analysis")
    f = modal.natural_frequencies_hz
    ansys_rows = []
    for r in range(3):
        printed_hz = thesis.TABLE_3_THEORETICAL_HZ[r]
        rows.append(
            comparison_row(
                f"mode {r + 1} natural frequency (Table 3, theoretical)",
                printed_hz,
                f[r],
                "Hz",
                rounding_note(printed_hz, f[r], "agrees to the thesis's rounding"),
            )
        )
        ansys_rows.append(
            comparison_row(
                f"mode {r + 1} natural frequency (Table 3, ANSYS)",
                thesis.TABLE_3_ANSYS_HZ[r],
                f[r],
                "Hz",
                "",
            )
        )
        rows.append(ansys_rows[-1])
    for row in ansys_rows:
        row["note"] = ansys_note([r["relative_difference"] for r in ansys_rows])
    shapes = modal.mode_shapes / modal.mode_shapes[0]  # each mode scaled to x1 = 1
    printed_matrix = np.array(thesis.MASS_NORMALISED_ROWS_ARE_MODES).T
    matrix_agrees = shapes_agree(printed_matrix, modal.mode_shapes)
    for r in range(3):
        printed_shape = thesis.EQ_2_7_MODE_SHAPES[r]
        rows.append(
            comparison_row(
                f"mode {r + 1} shape x2/x1 (Eq. 2.7)",
                printed_shape[1],
                shapes[1, r],
                "1",
                mode_shape_note(printed_shape, shapes[:, r], matrix_agrees),
            )
        )
    antisymmetric = int(np.argmin(np.abs(shapes[1])))  # the mode with the fuselage at rest
    printed_pair = "/".join(f"{v:g}" for v in printed_matrix[[0, 2], antisymmetric])
    matrix_note = "the thesis prints this matrix with one row per mode; " + (
        f"its slight asymmetry ({printed_pair}) is rounding"
        if matrix_agrees
        else "it differs from fusevib's by more than rounding"
    )
    for r in range(3):
        for i, dof in enumerate(model.dof_labels):
            rows.append(
                comparison_row(
                    f"mass-normalised mode {r + 1}, {dof}",
                    thesis.MASS_NORMALISED_ROWS_ARE_MODES[r][i],
                    modal.mode_shapes[i, r],
                    "kg^-1/2",
                    matrix_note,
                )
            )
    poly = characteristic_polynomial(model)
    for power, (printed, ours) in enumerate(zip(thesis.EQ_2_5_COEFFICIENTS, poly, strict=True)):
        rows.append(
            comparison_row(
                f"characteristic polynomial coefficient of lambda^{3 - power} (Eq. 2.5)",
                printed,
                ours,
                "SI (kg, N/m)",
                "Eq. 2.5 writes omega for lambda = omega^2",
            )
        )
    fig = plots.mode_shapes(
        model.dof_labels, modal.mode_shapes, f, title="Thesis 3-DOF model: mode shapes"
    )
    result.add_figure(
        figures_dir,
        "ch2_mode_shapes.png",
        "Mass-normalised mode shapes of the 3-DOF model (x1 wing 1, x2 fuselage, x3 wing 2).",
        fig,
    )
    write_columns_csv(
        figures_dir / "ch2_mode_shapes.csv",
        ["mode", "frequency_hz", *model.dof_labels],
        np.column_stack([np.arange(1, 4), f, modal.mode_shapes.T]),
    )

    # --- Generalised forces and the step response (Eqs. 2.15-2.21) ------------------------
    progress("chapter 2: step and sine responses")
    step, sine = preset.load("step"), preset.load("sine")
    assert isinstance(sine, SineLoad)
    Q_step = modal.mode_shapes.T @ step.forces.force_vector(model.dof_labels)
    Q_sine = modal.mode_shapes.T @ sine.forces.force_vector(model.dof_labels)
    for r in range(3):
        rows.append(
            comparison_row(
                f"step generalised force Q{r + 1} (after Eq. 2.15)",
                thesis.Q_STEP[r],
                Q_step[r],
                "N kg^-1/2",
                rounding_note(thesis.Q_STEP[r], Q_step[r]),
            )
        )
        rows.append(
            comparison_row(
                f"sine generalised force amplitude Q{r + 1} (after Eq. 2.15)",
                thesis.Q_SINE_AMPLITUDE[r],
                Q_sine[r],
                "N kg^-1/2",
                "0 to round-off for equal wing forces on the antisymmetric mode"
                if abs(Q_sine[r]) <= ZERO_TOLERANCE * np.max(np.abs(Q_sine))
                else rounding_note(thesis.Q_SINE_AMPLITUDE[r], Q_sine[r]),
            )
        )
    dt = 0.001 if quick else 0.0005
    t = dt * np.arange(round(5.0 / dt) + 1)
    closed_step = closed_form_response(model, step, t)
    static = closed_form_response(model, step, [1e3]).values[0]
    for i, dof in enumerate(model.dof_labels):
        rows.append(
            comparison_row(
                f"step steady state {dof} (Eqs. 2.19-2.21)",
                thesis.STEP_STEADY_STATE_M[i],
                static[i],
                "m",
                "K^-1 F",
            )
        )
    sigma = modal.damping_ratios * modal.natural_frequencies_rad_s
    omega_n = modal.natural_frequencies_rad_s
    decay_note = damping_note(
        np.array(EQ_2_17_DECAY_RATES) / omega_n,
        np.array(thesis.STEP_DECAY_RATES) / omega_n,
        modal.damping_ratios,
    )
    for r, order in enumerate((0, 1, 2)):
        rows.append(
            comparison_row(
                f"mode {r + 1} decay rate zeta*omega (Eqs. 2.19-2.21)",
                thesis.STEP_DECAY_RATES[r],
                sigma[order],
                "1/s",
                decay_note,
            )
        )
        rows.append(
            comparison_row(
                f"mode {r + 1} damped frequency (Eqs. 2.19-2.21)",
                thesis.STEP_DAMPED_FREQUENCIES[r],
                modal.damped_frequencies_rad_s[order],
                "rad/s",
                damped_frequency_note(
                    r + 1,
                    thesis.STEP_DAMPED_FREQUENCIES[r],
                    modal.damped_frequencies_rad_s[order],
                    omega_n[order],
                ),
            )
        )
    system = structural_state_space(model, preset.input_dofs)
    step_gap, thesis_step_gap = _fuselage_time_case(
        result,
        figures_dir / "ch2_step_fuselage",
        t,
        closed=closed_step.channel("x2"),
        simulated=simulate(system, step.sample(t), dt=dt, hold=Hold.ZOH).outputs.channel("x2"),
        simulated_label="fusevib exact state-space (ZOH)",
        printed=thesis.eq_2_20_fuselage_step(t),
        printed_label="thesis Eq. 2.20",
        title="Fuselage response to the step load ({:g} N on wing 1, {:g} N on wing 2)".format(
            *step.forces.amplitudes
        ),
        caption="Fuselage step response (thesis Fig. 10).",
    )

    # --- Sine response (Eqs. 2.18, 2.22-2.23) -----------------------------------------------
    w = f"{sine.angular_frequency:g}"  # sin(w t), rad/s
    sine_gap, _ = _fuselage_time_case(
        result,
        figures_dir / "ch2_sine_fuselage",
        t,
        closed=closed_form_response(model, sine, t).channel("x2"),
        simulated=simulate(system, sine.sample(t), dt=dt, hold=Hold.FOH).outputs.channel("x2"),
        simulated_label="fusevib exact state-space (FOH)",
        printed=thesis.eq_2_23_fuselage_sine(t),
        printed_label="thesis Eq. 2.23",
        title=f"Fuselage response to {sine.forces.amplitudes[0]:g} sin({w} t) N on both wings",
        caption=f"Fuselage sine response (thesis Fig. 11). The load is sin({w} t), i.e. {w} rad/s, "
        "as in the thesis's equations.",
    )

    def fuselage_amplitude(load: SineLoad) -> float:
        H = frf_full(model, preset.input_dofs, [load.frequency_hz]).H[0, 1, :]
        return float(np.abs(H @ load.forces.amplitudes))

    steady_amp = fuselage_amplitude(sine)
    text_sine = thesis_3dof(sine_reading=SineReading.TEXT).load("sine")
    assert isinstance(text_sine, SineLoad)
    steady_amp_10hz = fuselage_amplitude(text_sine)
    rows.append(
        comparison_row(
            f"fuselage steady sine amplitude, sin({w} t) load (Eq. 2.23)",
            thesis.EQ_2_23_STEADY_AMPLITUDE_M,
            steady_amp,
            "m",
            f"Eq. 2.23 multiplies a step response by sin({w} t); fusevib's value is "
            f"the exact steady-state amplitude |H_x2({w} rad/s)| F",
        )
    )

    progress("chapter 2: state space and frequency response")
    eq_2_26, eq_2_26_note = frequency_response_section(
        preset, modal, result, figures_dir, quick=quick
    )
    result.metrics = {
        "dof_labels": list(model.dof_labels),
        "natural_frequencies_hz": f.tolist(),
        "damped_frequencies_hz": modal.damped_frequencies_hz.tolist(),
        "damping_ratios": modal.damping_ratios.tolist(),
        "mode_shapes": modal.mode_shapes.tolist(),
        "characteristic_polynomial": poly.tolist(),
        "step": {
            "steady_state_m": static.tolist(),
            "closed_form_vs_state_space_max_relative_difference": step_gap,
            "thesis_eq_2_20_vs_closed_form_max_relative_difference": thesis_step_gap,
            "dt_s": dt,
        },
        "sine": {
            "angular_frequency_rad_s": sine.angular_frequency,
            "fuselage_steady_amplitude_m": steady_amp,
            "fuselage_steady_amplitude_if_10_hz_m": steady_amp_10hz,
            "closed_form_vs_state_space_foh_max_relative_difference": sine_gap,
            "dt_s": dt,
        },
        "thesis_eq_2_26": eq_2_26,
    }
    id_rows, id_figures, id_metrics, id_notes = identification_section(
        preset, figures_dir, dt=dt, quick=quick, row=comparison_row, progress=progress
    )
    rows.extend(id_rows)
    result.figures.extend(id_figures)
    result.metrics["identification"] = id_metrics
    result.notes = [
        "Eq. 2.7 prints mode shapes "
        + ", ".join(shape_text(printed) for printed in thesis.EQ_2_7_MODE_SHAPES)
        + "; the modes of the thesis's own M and K are "
        + ", ".join(shape_text(shapes[:, r]) for r in range(3))
        + f" (its mass-normalised matrix {'agrees' if matrix_agrees else 'disagrees'} "
        "with fusevib).",
        f"The text calls the sine load '{text_sine.frequency_hz:g} Hz' but the equations use "
        f"sin({w} t): {w} rad/s. "
        f"fusevib follows the equations (steady fuselage amplitude {steady_amp * 1e3:.4f} mm); "
        f"at {text_sine.frequency_hz:g} Hz it would be {steady_amp_10hz * 1e3:.5f} mm "
        "(SineReading.TEXT, the other reading the preset offers).",
        f"Eqs. 2.22-2.23 multiply a step-type response by sin({w} t); fusevib evaluates the "
        "Duhamel integral of the sine exactly (steady state plus the free decay that starts it "
        "from rest).",
        eq_2_26_note,
        decay_note + ".",
        *id_notes,
    ]
    return result
