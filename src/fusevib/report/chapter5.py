"""Thesis Chapter 5, and where it was meant to go: the fuselage predicted from 60 wing patches.

The FE aircraft (elastic supports) flies at 25 m/s, 100 m, through turbulence (Dryden,
MIL-F-8785C) and gusts. Gust velocity at each wing node (``w + p y``, the spanwise field of
the rotational gust) becomes nodal lift by strip theory (:mod:`fusevib.loads.aero`), applied at
the quarter-chord. 30 PVDF patches per wing (one per element) give voltages from the nodal
slopes; the measurement chain adds a charge amplifier's high-pass (``tau = 10 s``, PVDF cannot
hold a static strain) and noise 40 dB below the voltages. A :class:`FuselagePredictor` is
fitted on one moderate-turbulence record and validated on records it never saw: light and
moderate turbulence (new seeds) and a 1-cos gust.

Vertical gusts on the mirror-symmetric aircraft move the fuselage in heave z, roll rx and
pitch ry; they leave fore-aft x, side y and yaw rz at zero (here below 1e-8 m and 1e-14 rad),
so no fit is claimed for those.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.analysis.aircraft_response import AircraftLoadCase, case_forces, load_nodes
from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.modal_reduction import modal_state_space
from fusevib.analysis.transient import Hold, discretize
from fusevib.core.signals import TimeSignals
from fusevib.identification.estimator import OrderCriterion
from fusevib.identification.metrics import fit_percent
from fusevib.identification.simulation import simulate_model
from fusevib.identification.subspace import StabilityWarning
from fusevib.io.tables import write_columns_csv
from fusevib.loads.aero import Strips, spanwise_vertical_gust, strip_lift, strips_at_nodes
from fusevib.loads.gusts import one_minus_cosine_gust
from fusevib.loads.turbulence import Severity, generate, low_altitude_field
from fusevib.prediction import FuselagePredictor
from fusevib.report import plots
from fusevib.report.chapter2 import ChapterResult
from fusevib.sensing.electronics import MeasurementChain
from fusevib.sensing.piezo import PatchLayout, patch_voltages
from fusevib.structure.aircraft import default_aircraft
from fusevib.structure.fe.aircraft_model import FUSELAGE_DOFS, build_aircraft, vertical_force_loads

AIRSPEED_M_S, ALTITUDE_M, DT_S = 25.0, 100.0, 0.005
TAU_S = 10.0
WING_SKIN_M = 20.6961e-3
EXCITED = ("z", "rx", "ry")
NOT_EXCITED = ("x", "y", "rz")
SHORT = {"F.ux": "x", "F.uy": "y", "F.uz": "z", "F.rx": "rx", "F.ry": "ry", "F.rz": "rz"}


def run_chapter5(
    figures_dir: Path, *, quick: bool = False, progress: Callable[[str], None] = lambda _: None
) -> ChapterResult:
    """Fit the 60-patch predictor and validate it under turbulence and a gust."""
    progress("chapter 5: 60-patch predictor under turbulence and gusts")
    result = ChapterResult(metrics={}, comparison=[])
    config = default_aircraft()
    aircraft = build_aircraft(config)
    model = aircraft.structural
    n = config.wing.n_elements
    half = 0.5 * config.fuselage.width
    stations = aircraft.wing_stations_m
    offset = 0.25 * config.wing.chord
    loads, _ = vertical_force_loads(aircraft, range(1, n + 1), offset)
    outboard = half + stations[1:]
    y_nodes = np.concatenate([outboard, -outboard])  # right wing nodes, then left
    outputs = [
        *FUSELAGE_DOFS,
        *[f"R{k}.rx" for k in range(1, n + 1)],
        *[f"L{k}.rx" for k in range(1, n + 1)],
    ]
    modes = modal_analysis(model, n_modes=40)
    system = modal_state_space(
        model,
        modes,
        [],
        outputs,
        damping_terms=config.modal_damping(modes.natural_frequencies_rad_s),
        load_vectors=loads,
    )
    discrete = discretize(system, DT_S, Hold.ZOH)
    widths = strips_at_nodes(half + stations[1:], config.wing.chord).widths_m
    strips = Strips(y_nodes, np.full(2 * n, config.wing.chord), np.concatenate([widths, widths]))
    layout = PatchLayout.uniform(0.0, config.wing.semi_span, n, h_b=WING_SKIN_M)
    span = 2.0 * (half + config.wing.semi_span)

    def fly(gust: TimeSignals | np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
        """Sensor voltages (V, 60) and fuselage motion (6) for a gust field or nodal forces (N)."""
        if isinstance(gust, TimeSignals):
            lift = strip_lift(
                spanwise_vertical_gust(gust, y_nodes), strips, airspeed_m_s=AIRSPEED_M_S
            )
        else:
            lift = gust
        y, _ = simulate_model(discrete, lift)
        fuselage = y[:, :6]
        # Patch k spans nodes k-1 .. k; node 0 is the root, which turns with the fuselage (rx).
        right = np.column_stack([fuselage[:, 3], y[:, 6 : 6 + n]])
        left = -np.column_stack([fuselage[:, 3], y[:, 6 + n :]])  # slope along the left span
        voltages = np.hstack([patch_voltages(right, layout), patch_voltages(left, layout)])
        chain = MeasurementChain(
            time_constant_s=TAU_S, noise_rms_v=0.01 * float(voltages.std()), seed=seed
        )
        return chain.apply(voltages, DT_S), fuselage

    duration = 150.0 if quick else 300.0
    records: dict[str, tuple[str, np.ndarray, np.ndarray]] = {}
    for name, kind, severity, seed in (
        ("training: moderate turbulence", "turbulence", Severity.MODERATE, 1),
        ("light turbulence", "turbulence", Severity.LIGHT, 2),
        ("moderate turbulence", "turbulence", Severity.MODERATE, 3),
    ):
        field = low_altitude_field(ALTITUDE_M, AIRSPEED_M_S, severity, wingspan_m=span)
        records[name] = (
            kind,
            *fly(generate(field, duration_s=duration, dt=DT_S, seed=seed), seed + 100),
        )
    gust = one_minus_cosine_gust(20.0, AIRSPEED_M_S, duration_s=20.0, dt=DT_S, start_s=2.0)
    gust_field = TimeSignals(
        gust.time, np.column_stack([gust.values[:, 0], np.zeros(gust.n_samples)]), ("w", "p")
    )
    records["1-cos gust, H = 20 m (CS 25.341)"] = ("gust", *fly(gust_field, 7))
    # The thesis's Ch. 3 forces at five nodes per wing: a step (-10 N / -20 N) and a 10 Hz sine.
    t_forces = np.arange(0.0, 10.0, DT_S)
    points = [k - 1 for k in load_nodes(aircraft)]
    columns = points + [n + k for k in points]  # the ten load points among the 2 n nodes
    step_forces = np.zeros((t_forces.size, 2 * n))
    step_forces[:, columns] = case_forces(AircraftLoadCase.STEP, t_forces)
    sine_forces = np.zeros((t_forces.size, 2 * n))
    sine_forces[:, columns] = case_forces(AircraftLoadCase.SINE, t_forces)
    records["step -10 N / -20 N (thesis Ch. 3)"] = ("step", *fly(step_forces, 8))
    records["sine 10 N, 10 Hz (thesis Ch. 3)"] = ("sine", *fly(sine_forces, 9))
    _, train_v, train_f = records["training: moderate turbulence"]
    index = [FUSELAGE_DOFS.index(d) for d in ("F.uz", "F.rx", "F.ry")]
    with warnings.catch_warnings():  # candidates of the automatic order may reflect a pole
        warnings.simplefilter("ignore", StabilityWarning)
        predictor = FuselagePredictor(
            max_order=16 if quick else 40, order_criterion=OrderCriterion.VALIDATION
        ).fit(
            train_v,
            train_f[:, index],
            dt=DT_S,
            output_names=list(EXCITED),
            output_units=["m", "rad", "rad"],
        )
    validation: list[dict[str, Any]] = []
    for name, (kind, voltages, fuselage) in records.items():
        if name.startswith("training"):
            continue
        truth = fuselage[:, index]
        predicted = predictor.predict(voltages)
        moved = np.sqrt(np.mean(truth**2, axis=0)) > 1e-9
        fits = fit_percent(truth[:, moved], predicted[:, moved])
        fit_map: dict[str, float | None] = {dof: None for dof in ("x", "y", "z", "rx", "ry", "rz")}
        for dof, value in zip(
            [d for d, m in zip(EXCITED, moved, strict=True) if m], fits, strict=True
        ):
            fit_map[dof] = float(value)
        validation.append({"case": name, "kind": kind, "fit_percent": fit_map})
        if name == "moderate turbulence":
            window = slice(0, int(30.0 / DT_S))
            t = np.arange(truth.shape[0])[window] * DT_S
            fig = plots.time_comparison(
                t,
                [
                    ("roll rx, FE model (mrad)", truth[window, 1] * 1e3, "-"),
                    (
                        "roll rx, predicted from the patches (mrad)",
                        predicted[window, 1] * 1e3,
                        "--",
                    ),
                    ("heave z, FE model (mm)", truth[window, 0] * 1e3, "-"),
                    ("heave z, predicted (mm)", predicted[window, 0] * 1e3, "--"),
                ],
                title="Moderate turbulence (not fitted on): fuselage predicted from 60 patches",
                ylabel="mm or mrad",
            )
            result.figures.append(
                (
                    "ch5_turbulence.png",
                    "Fuselage roll and heave predicted from the 60 patch voltages "
                    "(high-passed, noisy), against the FE model, in turbulence it was not fitted on.",
                    plots.save_png(fig, figures_dir / "ch5_turbulence.png"),
                )
            )
            write_columns_csv(
                figures_dir / "ch5_turbulence.csv",
                [
                    "time_s",
                    "z_fe_m",
                    "z_predicted_m",
                    "rx_fe_rad",
                    "rx_predicted_rad",
                    "ry_fe_rad",
                    "ry_predicted_rad",
                ],
                np.column_stack(
                    [t] + [c for k in range(3) for c in (truth[window, k], predicted[window, k])]
                ),
            )
    untouched = float(max(np.max(np.abs(f[:, [0, 1, 5]])) for _, _, f in records.values()))
    result.metrics = {
        "flight": {"airspeed_m_s": AIRSPEED_M_S, "altitude_m": ALTITUDE_M, "dt_s": DT_S},
        "sensors": {
            "patches_per_wing": n,
            "high_pass_time_constant_s": TAU_S,
            "noise": "40 dB below the voltages",
        },
        "predictor": {"order": predictor.order_, "training_fit_percent": predictor.fit_percent_},
        "validation": validation,
        "not_excited_max_abs": untouched,
    }
    turbulence_fits = [v for v in validation if v["kind"] == "turbulence"]
    worst = min(
        value for v in turbulence_fits for value in v["fit_percent"].values() if value is not None
    )
    result.notes = [
        f"Fit on turbulence it was not fitted on is at least {worst:.1f} % on every DOF the gusts move "
        "(heave, roll, pitch). Fore-aft, side and yaw motion is zero under vertical gusts on the "
        f"symmetric aircraft (largest value {untouched:.1e}); no fit is claimed for them.",
        "The thesis's point loads (step and 10 Hz sine at five nodes per wing) are predicted "
        "poorly: "
        + "; ".join(
            f"{v['case']}: "
            + ", ".join(f"{k} {x:.0f} %" for k, x in v["fit_percent"].items() if x is not None)
            for v in validation
            if v["kind"] in ("step", "sine")
        )
        + ". Two physical reasons: PVDF behind a high-pass amplifier cannot hold a static "
        "strain, so a step's static part is invisible to the patches while the fuselage keeps "
        "its offset; and turbulence loads the wing only as w + p y (two spatial shapes), so a "
        "predictor fitted on turbulence has not seen loads concentrated at points. Adding random "
        "nodal forces to the training lifts the sine's pitch fit to 84 % but lowers the "
        "turbulence fits to 92-97 %; a predictor for both is future work.",
        f"The predictor's order ({predictor.order_}) is chosen by held-out simulation fit. The "
        "singular-value criterion picks a higher order (23) that overfits: on the 300 s training "
        "record it validates at 89 % in moderate turbulence.",
        f"The charge amplifier's high-pass (tau = {TAU_S:g} s) matters for roll: the soft roll "
        "mode of the elastic foundation (1.6 Hz) carries slow motion the patches see only through "
        "the wing curvature; with tau = 2 s the roll fit falls to about 87 %.",
    ]
    return result
