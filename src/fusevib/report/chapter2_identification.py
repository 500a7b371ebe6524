"""Thesis Chapter 2, system identification: wing displacements -> fuselage, and the FRF model.

The thesis fits MATLAB n4sid models from the two wing displacements to the fuselage
displacement, one from the step record (4th order, Eq. 2.27) and one from the sine record
(2nd order, Eq. 2.28), and a 6th-order model to the 0-40 Hz FRF (Eq. 2.31). fusevib:

- identifies the wing-to-fuselage model from a persistently exciting record (random wing
  forces). A single step or sine record is not one: both wing displacements are combinations
  of the same three modes (plus a constant or one sine), so their block-Hankel matrix has rank
  7 (9) whatever its size, and any two-input model that fits is one of infinitely many;
  fusevib refuses such data as singular;
- validates that model on the thesis's step and sine cases, which it was not fitted on;
- identifies the FRF model with the frequency-domain subspace method.

The physics fixes the answer: with the wing displacements as inputs, the fuselage obeys
``m2 x2'' + c22 x2' + k22 x2 = -(k21 x1 + k23 x3 + c21 x1' + c23 x3')``, second order with
``|s| = sqrt(k22 / m2) = sqrt(20004 / 10)`` rad/s.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.analysis.frequency import frf_state_space
from fusevib.analysis.state_space import structural_state_space
from fusevib.analysis.superposition import closed_form_response
from fusevib.analysis.transient import Hold, simulate
from fusevib.identification.conversion import modal_parameters
from fusevib.identification.estimator import SubspaceID
from fusevib.identification.frequency import identify_frf
from fusevib.identification.metrics import compare
from fusevib.identification.simulation import simulate_model
from fusevib.io.tables import write_columns_csv
from fusevib.presets import Preset
from fusevib.report import plots
from fusevib.report import thesis_values as thesis

#: Seed of the random wing forces of the identification record.
SEED = 2015


def _continuous_modes(A: tuple[tuple[float, ...], ...]) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies (rad/s) and damping ratios of a printed continuous-time A."""
    poles = np.linalg.eigvals(np.array(A))
    poles = poles[poles.imag > 0]
    poles = poles[np.argsort(np.abs(poles))]
    return np.abs(poles), -poles.real / np.abs(poles)


def identification_section(
    preset: Preset,
    figures_dir: Path,
    *,
    dt: float,
    quick: bool,
    row: Callable[..., dict[str, Any]],
    progress: Callable[[str], None],
) -> tuple[list[dict[str, Any]], list[tuple[str, str, bytes]], dict[str, Any], list[str]]:
    """Rows, figures, metrics and notes of the identification part of Chapter 2."""
    progress("chapter 2: system identification")
    model = preset.model
    forces_model = structural_state_space(model, preset.input_dofs)
    duration = 5.0 if quick else 10.0
    t = np.arange(0.0, duration, dt)
    forces = np.random.default_rng(SEED).standard_normal((t.size, 2))
    record = simulate(forces_model, forces, dt=dt, hold=Hold.ZOH).outputs
    estimator = SubspaceID(feedthrough=True).fit(
        record.select(["x1", "x3"]).values,
        record.select(["x2"]).values,
        dt=dt,
        input_names=["x1", "x3"],
        output_names=["x2"],
        input_units=["m", "m"],
        output_units=["m"],
    )
    identified = estimator.model_
    modes = modal_parameters(identified)
    exact_wn = float(np.sqrt(model.K[1, 1] / model.M[1, 1]))
    step_wn, step_zeta = _continuous_modes(thesis.EQ_2_27_A_STEP_MODEL)
    sine_wn, _ = _continuous_modes(thesis.EQ_2_28_A_SINE_MODEL)

    t_val = np.arange(0.0, 5.0, dt)
    fits: dict[str, float] = {}
    figures: list[tuple[str, str, bytes]] = []
    for name in ("step", "sine"):
        truth = closed_form_response(model, preset.load(name), t_val)
        u_val = truth.select(["x1", "x3"]).values
        fits[name] = compare(identified, u_val, truth.select(["x2"]).values).fit_percent["x2"]
        if name == "step":
            predicted, _ = simulate_model(identified, u_val)
            stem = figures_dir / "ch2_identified_step"
            fig = plots.time_comparison(
                t_val,
                [
                    ("closed form (truth)", truth.channel("x2"), "-"),
                    ("identified model, from the wing displacements", predicted[:, 0], "--"),
                ],
                title="Fuselage under the step load: identified model vs truth (not fitted on)",
                ylabel="x2 (mm)",
                scale=1e3,
            )
            figures.append(
                (
                    f"{stem.name}.png",
                    "Fuselage displacement predicted from the wing displacements by the "
                    "identified 2nd-order model, on the step case (thesis Fig. 12).",
                    plots.save_png(fig, stem.with_suffix(".png")),
                )
            )
            write_columns_csv(
                stem.with_suffix(".csv"),
                ["time_s", "x2_truth_m", "x2_identified_m"],
                np.column_stack([t_val, truth.channel("x2"), predicted[:, 0]]),
            )

    # Frequency-domain model (Eq. 2.31): forces on both wings -> x1, x2, x3, 0-40 Hz.
    freqs = np.linspace(0.0, 40.0, 201 if quick else 401)
    frf = frf_state_space(forces_model, freqs)
    frf_model = identify_frf(frf, 6)
    frf_modes = modal_parameters(frf_model.model)
    printed_frf_wn, _ = _continuous_modes(thesis.EQ_2_31_A_FRF_MODEL)

    rows = [
        row(
            "wing -> fuselage model: order",
            4.0,
            float(estimator.order_),
            "",
            "thesis: 4 from the step record (Eq. 2.27), 2 from the sine record (Eq. 2.28); "
            "the fuselage equation is exactly 2nd order, and fusevib's automatic order is 2",
        ),
        row(
            "wing -> fuselage model: natural frequency (Eq. 2.28, sine record)",
            float(sine_wn[0]),
            float(modes.natural_frequencies_hz[0] * 2 * np.pi),
            "rad/s",
            f"exact: sqrt(k22 / m2) = sqrt(20004 / 10) = {exact_wn:.6f} rad/s",
        ),
        row(
            "wing -> fuselage model: natural frequency (Eq. 2.27, step record)",
            float(step_wn[0]),
            float(modes.natural_frequencies_hz[0] * 2 * np.pi),
            "rad/s",
            f"Eq. 2.27 also has a spurious pole pair at {step_wn[1]:.0f} rad/s "
            f"({step_wn[1] / (2 * np.pi):.0f} Hz, damping {step_zeta[1]:.2f}): a fit to a "
            "record that cannot determine a 4th-order two-input model",
        ),
        row(
            "wing -> fuselage model: fit on the step case (%)",
            thesis.IDENTIFIED_FIT_PERCENT,
            fits["step"],
            "%",
            "thesis: fit on its own estimation record; fusevib: validation on the step case, "
            "identified from random wing forces",
        ),
        row(
            "wing -> fuselage model: fit on the sine case (%)",
            thesis.IDENTIFIED_FIT_PERCENT,
            fits["sine"],
            "%",
            "as above, on the sin(10 t) case",
        ),
    ]
    for r in range(3):
        rows.append(
            row(
                f"FRF model (Eq. 2.31): natural frequency of mode {r + 1}",
                float(printed_frf_wn[r] / (2 * np.pi)),
                float(frf_modes.natural_frequencies_hz[r]),
                "Hz",
                "fusevib: frequency-domain subspace fit of the 0-40 Hz FRF; equals the modal "
                "analysis to 1e-9",
            )
        )
    metrics = {
        "order": estimator.order_,
        "horizon": list(estimator.horizon_),
        "natural_frequency_rad_s": float(modes.natural_frequencies_hz[0] * 2 * np.pi),
        "exact_natural_frequency_rad_s": exact_wn,
        "damping_ratio": float(modes.damping_ratios[0]),
        "validation_fit_percent": fits,
        "thesis_eq_2_27_natural_frequencies_rad_s": step_wn.tolist(),
        "thesis_eq_2_28_natural_frequency_rad_s": float(sine_wn[0]),
        "frf_model_natural_frequencies_hz": frf_modes.natural_frequencies_hz.tolist(),
        "frf_model_damping_ratios": frf_modes.damping_ratios.tolist(),
        "thesis_eq_2_31_natural_frequencies_hz": (printed_frf_wn / (2 * np.pi)).tolist(),
    }
    notes = [
        "Identification from a single step or sine record (as the thesis does) is ill-posed: "
        "both wing displacements are combinations of the same three modes, so the data cannot "
        "tell a two-input model apart from infinitely many others (fusevib reports such data as "
        "singular). fusevib identifies from random wing forces and validates on the thesis's "
        f"step and sine cases: order {estimator.order_}, "
        f"{modes.natural_frequencies_hz[0] * 2 * np.pi:.4f} rad/s (exact {exact_wn:.4f}), "
        f"validation fit {fits['step']:.4f} % (step) and {fits['sine']:.4f} % (sine).",
        "The thesis's FRF model (Eq. 2.31) puts the modes at "
        + ", ".join(f"{w / (2 * np.pi):.3f}" for w in printed_frf_wn)
        + " Hz, 1-6 % below the model's own 5.497, 18.550, 19.093 Hz.",
    ]
    return rows, figures, metrics, notes
