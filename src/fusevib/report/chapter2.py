"""Thesis Chapter 2: the 3-DOF wing-fuselage-wing lumped model, reproduced and corrected.

:func:`run_chapter2` computes every Chapter 2 number fusevib reproduces, writes the figures
and the data behind them into a directory, and returns the metrics and comparison rows.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fusevib.analysis.frequency import frf_full, frf_modal, frf_state_space
from fusevib.analysis.modal import characteristic_polynomial, modal_analysis
from fusevib.analysis.state_space import structural_state_space
from fusevib.analysis.superposition import closed_form_response
from fusevib.analysis.transient import Hold, simulate
from fusevib.io.tables import write_columns_csv
from fusevib.loads.deterministic import SineLoad
from fusevib.presets import SineReading, thesis_3dof, thesis_eq_2_26_state_space
from fusevib.report import plots
from fusevib.report import thesis_values as thesis
from fusevib.report.chapter2_identification import identification_section
from fusevib.report.chapter_result import ChapterResult, comparison_row

if TYPE_CHECKING:
    pass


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
    for r in range(3):
        rows.append(
            comparison_row(
                f"mode {r + 1} natural frequency (Table 3, theoretical)",
                thesis.TABLE_3_THEORETICAL_HZ[r],
                f[r],
                "Hz",
                "agrees to the thesis's rounding",
            )
        )
        rows.append(
            comparison_row(
                f"mode {r + 1} natural frequency (Table 3, ANSYS)",
                thesis.TABLE_3_ANSYS_HZ[r],
                f[r],
                "Hz",
                "the thesis's ANSYS model differs from its own lumped model by up to 0.8 %",
            )
        )
    ratios = modal.mode_shapes[1] / modal.mode_shapes[0]
    for r in range(3):
        printed = thesis.EQ_2_7_MODE_SHAPES[r][1]
        rows.append(
            comparison_row(
                f"mode {r + 1} shape x2/x1 (Eq. 2.7)",
                printed,
                ratios[r],
                "1",
                "Eq. 2.7 is wrong for modes 1 and 3 ([1, 1, 1] is not a mode; the solution of "
                "(K - w^2 M) x = 0 is [1, 2.478, 1]); its mass-normalised matrix is right"
                if r != 1
                else "antisymmetric mode, fuselage at rest",
            )
        )
    for r in range(3):
        for i, dof in enumerate(model.dof_labels):
            rows.append(
                comparison_row(
                    f"mass-normalised mode {r + 1}, {dof}",
                    thesis.MASS_NORMALISED_ROWS_ARE_MODES[r][i],
                    modal.mode_shapes[i, r],
                    "kg^-1/2",
                    "the thesis prints this matrix with one row per mode; its slight asymmetry "
                    "(0.4997/-0.5003) is rounding",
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
                "rounding",
            )
        )
        rows.append(
            comparison_row(
                f"sine generalised force amplitude Q{r + 1} (after Eq. 2.15)",
                thesis.Q_SINE_AMPLITUDE[r],
                Q_sine[r],
                "N kg^-1/2",
                "exactly 0 for equal wing forces on the antisymmetric mode"
                if r == 1
                else "rounding",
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
    for r, order in enumerate((0, 1, 2)):
        rows.append(
            comparison_row(
                f"mode {r + 1} decay rate zeta*omega (Eqs. 2.19-2.21)",
                thesis.STEP_DECAY_RATES[r],
                sigma[order],
                "1/s",
                "Eq. 2.17 uses 0.6909, 2.3310, 2.3994 (2 %, not 5 %); Eqs. 2.19-2.21 use 5 %",
            )
        )
        rows.append(
            comparison_row(
                f"mode {r + 1} damped frequency (Eqs. 2.19-2.21)",
                thesis.STEP_DAMPED_FREQUENCIES[r],
                modal.damped_frequencies_rad_s[order],
                "rad/s",
                "the thesis uses the undamped 116.55 rad/s for mode 2" if r == 1 else "rounding",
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
        title="Fuselage response to the step load (-5 N on wing 1, -10 N on wing 2)",
        caption="Fuselage step response (thesis Fig. 10).",
    )

    # --- Sine response (Eqs. 2.18, 2.22-2.23) -----------------------------------------------
    sine_gap, _ = _fuselage_time_case(
        result,
        figures_dir / "ch2_sine_fuselage",
        t,
        closed=closed_form_response(model, sine, t).channel("x2"),
        simulated=simulate(system, sine.sample(t), dt=dt, hold=Hold.FOH).outputs.channel("x2"),
        simulated_label="fusevib exact state-space (FOH)",
        printed=thesis.eq_2_23_fuselage_sine(t),
        printed_label="thesis Eq. 2.23",
        title="Fuselage response to -5 sin(10 t) N on both wings",
        caption="Fuselage sine response (thesis Fig. 11). The load is sin(10 t), i.e. 10 rad/s, "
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
            "fuselage steady sine amplitude, sin(10 t) load (Eq. 2.23)",
            thesis.EQ_2_23_STEADY_AMPLITUDE_M,
            steady_amp,
            "m",
            "Eq. 2.23 multiplies a step response by sin(10 t); fusevib's value is "
            "the exact steady-state amplitude |H_x2(10 rad/s)| F",
        )
    )

    # --- Eq. 2.26 state space and the FRF (Figs. 15-16) -------------------------------------
    progress("chapter 2: state space and frequency response")
    eq226 = thesis_eq_2_26_state_space()
    printed_poles = eq226.poles()
    printed_poles = printed_poles[printed_poles.imag > 0]
    printed_poles = printed_poles[np.argsort(np.abs(printed_poles))]
    printed_zeta = -printed_poles.real / np.abs(printed_poles)
    C_implied = -np.diag([2.0, 10.0, 2.0]) @ eq226.A[3:, 3:]
    asymmetry = float(np.max(np.abs(C_implied - C_implied.T)))
    n_freq = 201 if quick else 801
    freqs = np.linspace(0.0, 40.0, n_freq)
    both = np.array([1.0, 1.0])  # 1 N on both wings, as in the thesis's harmonic analysis
    H_full = frf_full(model, preset.input_dofs, freqs).H[:, 1, :] @ both
    H_modal = frf_modal(modal, preset.input_dofs, freqs).H[:, 1, :] @ both
    H_printed = frf_state_space(eq226, freqs).H[:, 0, :] @ both
    fig = plots.bode(
        freqs,
        [
            ("fusevib (full matrices)", H_full, "-"),
            ("fusevib (modal superposition)", H_modal, "--"),
            ("thesis Eq. 2.26 as printed", H_printed, ":"),
        ],
        title="Fuselage receptance x2 / F, 1 N on both wings",
        unit="m/N",
    )
    result.add_figure(
        figures_dir,
        "ch2_frf_fuselage.png",
        "Bode magnitude and phase of the fuselage response (thesis Figs. 15-16).",
        fig,
    )
    write_columns_csv(
        figures_dir / "ch2_frf_fuselage.csv",
        [
            "frequency_hz",
            "mag_full_m_per_N",
            "phase_full_deg",
            "mag_thesis_eq_2_26_m_per_N",
            "phase_thesis_eq_2_26_deg",
        ],
        np.column_stack(
            [
                freqs,
                np.abs(H_full),
                np.degrees(np.angle(H_full)),
                np.abs(H_printed),
                np.degrees(np.angle(H_printed)),
            ]
        ),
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
        "thesis_eq_2_26": {
            "damping_ratios": printed_zeta.tolist(),
            "implied_damping_matrix_max_asymmetry_n_s_per_m": asymmetry,
        },
    }
    id_rows, id_figures, id_metrics, id_notes = identification_section(
        preset, figures_dir, dt=dt, quick=quick, row=comparison_row, progress=progress
    )
    rows.extend(id_rows)
    result.figures.extend(id_figures)
    result.metrics["identification"] = id_metrics
    result.notes = [
        "Eq. 2.7 prints mode shapes [1, 1, 1], [1, 0, -1], [1, -0.4, 1]; the modes of the "
        "thesis's own M and K are [1, 2.478, 1], [1, 0, -1], [1, -0.161, 1] (its "
        "mass-normalised matrix agrees with fusevib).",
        "The text calls the sine load '10 Hz' but the equations use sin(10 t): 10 rad/s. "
        f"fusevib follows the equations (steady fuselage amplitude {steady_amp * 1e3:.4f} mm); "
        f"at 10 Hz it would be {steady_amp_10hz * 1e3:.5f} mm (`--sine-reading text`).",
        "Eqs. 2.22-2.23 multiply a step-type response by sin(10 t); fusevib evaluates the "
        "Duhamel integral of the sine exactly (steady state plus the free decay that starts it from rest).",
        "Table 4 / Eq. 2.26 use inconsistent dashpot values (b2 = 14.1436 N s/m in the wing rows, "
        f"31.626 N s/m in the fuselage row): the implied damping matrix is asymmetric by {asymmetry:.2f} N s/m, "
        "and its modal damping ratios are "
        + ", ".join(f"{z:.4f}" for z in printed_zeta)
        + " instead of 0.05. fusevib uses the symmetric modal damping C = M X diag(2 zeta omega) X^T M.",
        "Eq. 2.17 uses decay rates of 2 % damping while Eqs. 2.19-2.21 use 5 %.",
        *id_notes,
    ]
    return result
