"""Thesis Chapter 5, and where it was meant to go: the fuselage predicted from 60 wing patches.

The FE aircraft (elastic supports) flies at 25 m/s, 100 m, through turbulence (Dryden,
MIL-F-8785C) and gusts. Gust velocity at each wing node (``w + p y``, the spanwise field of
the rotational gust) becomes nodal lift by strip theory (:mod:`fusevib.loads.aero`), applied at
the quarter-chord. 30 PVDF patches per wing (one per element) give voltages from the FE slopes
(:func:`fusevib.sensing.piezo.wing_patch_voltages`, outputs of the modal model); the
measurement chain adds a charge amplifier's high-pass (``tau = 10 s``, PVDF cannot hold a
static strain) and noise 40 dB below the voltages. A :class:`FuselagePredictor` is fitted on
one moderate-turbulence record and validated on records it never saw: light and moderate
turbulence (new seeds), a 1-cos gust, and the thesis's step and sine point loads.

Two design questions are answered on the same records: the predictor's inputs (the patch
voltages themselves, or the deflections rebuilt from them, root frame) and the accuracy cost
of a lead time (predicting ``t + lead`` to cover an actuator's latency). The thesis's static
Chapter 5 cases (:mod:`fusevib.report.chapter5_static`) come first.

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
from fusevib.report.chapter5_static import run_static_cases
from fusevib.report.chapter_result import ChapterResult
from fusevib.sensing.electronics import MeasurementChain
from fusevib.sensing.piezo import PatchLayout, wing_patch_voltages
from fusevib.sensing.reconstruction import Boundary, reconstruct
from fusevib.structure.aircraft import default_aircraft
from fusevib.structure.fe.aircraft_model import FUSELAGE_DOFS, build_aircraft, vertical_force_loads
from fusevib.structure.fe.wing_fields import WingSide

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
    static = run_static_cases(figures_dir, result)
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
    layout = PatchLayout.uniform(0.0, config.wing.semi_span, n, h_b=WING_SKIN_M)
    # Outputs: the fuselage's six DOF, then the 60 open-circuit patch voltages (right wing,
    # then left), read from the FE slopes as extra outputs of the modal model.
    sensors = np.vstack(
        [wing_patch_voltages(aircraft, side, layout) for side in (WingSide.RIGHT, WingSide.LEFT)]
    )
    modes = modal_analysis(model, n_modes=40)
    system = modal_state_space(
        model,
        modes,
        [],
        list(FUSELAGE_DOFS),
        damping_terms=config.modal_damping(modes.natural_frequencies_rad_s),
        load_vectors=loads,
        output_vectors=sensors,
        output_names=[f"V_{side}{k}" for side in "RL" for k in range(1, n + 1)],
        output_units=["V"] * (2 * n),
    )
    discrete = discretize(system, DT_S, Hold.ZOH)
    widths = strips_at_nodes(half + stations[1:], config.wing.chord).widths_m
    strips = Strips(y_nodes, np.full(2 * n, config.wing.chord), np.concatenate([widths, widths]))
    span = 2.0 * (half + config.wing.semi_span)

    def fly(
        gust: TimeSignals | np.ndarray, seed: int, name: str = ""
    ) -> tuple[np.ndarray, np.ndarray]:
        """Sensor voltages (V, 60) and fuselage motion (6) for a gust field or nodal forces (N)."""
        if isinstance(gust, TimeSignals):
            lift = strip_lift(
                spanwise_vertical_gust(gust, y_nodes), strips, airspeed_m_s=AIRSPEED_M_S
            )
        else:
            lift = gust
        y, _ = simulate_model(discrete, lift)
        fuselage, voltages = y[:, :6], y[:, 6:]
        if name:
            raw[name] = (voltages, seed)
        return measure(voltages, seed, TAU_S), fuselage

    raw: dict[str, tuple[np.ndarray, int]] = {}  # open-circuit voltages and noise seed, by record

    def measure(voltages: np.ndarray, seed: int, tau: float) -> np.ndarray:
        """The measurement chain: high-pass of time constant tau, noise 40 dB down."""
        chain = MeasurementChain(
            time_constant_s=tau, noise_rms_v=0.01 * float(voltages.std()), seed=seed
        )
        return chain.apply(voltages, DT_S)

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
            *fly(generate(field, duration_s=duration, dt=DT_S, seed=seed), seed + 100, name),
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
    max_order = 12 if quick else 24  # vertical gusts excite five modes below 25 Hz (10 states)

    def rebuilt(voltages: np.ndarray) -> np.ndarray:
        """Deflections (m) at x_1 .. x_30 of each wing, root frame, from the 60 voltages."""
        return np.hstack(
            [
                reconstruct(part, layout, boundary=Boundary.ROOT_FRAME).deflection[:, 1:]
                for part in (voltages[:, :n], voltages[:, n:])
            ]
        )

    def fit_variant(
        inputs: np.ndarray | list[np.ndarray],
        lead: int = 0,
        *,
        outputs: np.ndarray | list[np.ndarray] | None = None,
        criterion: OrderCriterion = OrderCriterion.VALIDATION,
    ) -> FuselagePredictor:
        with warnings.catch_warnings():  # candidates of the automatic order may reflect a pole
            warnings.simplefilter("ignore", StabilityWarning)
            return FuselagePredictor(
                max_order=max_order, order_criterion=criterion, lead_samples=lead
            ).fit(
                inputs,
                train_f[:, index] if outputs is None else outputs,
                dt=DT_S,
                output_names=list(EXCITED),
                output_units=["m", "rad", "rad"],
            )

    predictor = fit_variant(train_v)
    from_deflections = fit_variant(rebuilt(train_v))
    comparison: list[dict[str, Any]] = []
    for name, (kind, voltages, fuselage) in records.items():
        if kind not in ("turbulence", "gust") or name.startswith("training"):
            continue
        truth = fuselage[:, index]
        moved = np.sqrt(np.mean(truth**2, axis=0)) > 1e-9
        row: dict[str, Any] = {"case": name}
        for label, chosen, inputs in (
            ("voltages", predictor, voltages),
            ("rebuilt_deflections", from_deflections, rebuilt(voltages)),
        ):
            values = fit_percent(truth[:, moved], chosen.predict(inputs)[:, moved])
            row[label] = {
                d: float(v)
                for d, v in zip(
                    [d for d, m in zip(EXCITED, moved, strict=True) if m], values, strict=True
                )
            }
        comparison.append(row)
    lead_cost: list[dict[str, Any]] = []
    _, check_v, check_f = records["moderate turbulence"]
    for lead in (0, 4) if quick else (0, 2, 4, 10):  # 0, 10, 20 and 50 ms at 200 Hz
        chosen = predictor if lead == 0 else fit_variant(train_v, lead)
        lead_cost.append(
            {
                "lead_s": lead * DT_S,
                "order": chosen.order_,
                "fit_percent": chosen.score(check_v, check_f[:, index]),
            }
        )
    variants = (
        {}
        if quick
        else _variants(records, raw, measure, fit_variant, fly, index, columns, t_forces.size, n)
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
            result.add_figure(
                figures_dir,
                "ch5_turbulence.png",
                "Fuselage roll and heave predicted from the 60 patch voltages "
                "(high-passed, noisy), against the FE model, in turbulence it was not fitted on.",
                fig,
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
        "inputs_voltages_vs_rebuilt_deflections": comparison,
        "lead_time_cost_moderate_turbulence": lead_cost,
        "variants": variants,
        "not_excited_max_abs": untouched,
        "static_cases": static,
    }
    result.tables.append(
        (
            "Predictor inputs: the 60 patch voltages, or the 60 deflections rebuilt from them "
            "(root frame); fit % on records not fitted on",
            ["case", "inputs", *EXCITED],
            [
                [row["case"], label.replace("_", " ")]
                + [f"{row[label][d]:.2f}" if d in row[label] else "not moved" for d in EXCITED]
                for row in comparison
                for label in ("voltages", "rebuilt_deflections")
            ],
        )
    )
    result.tables.append(
        (
            "The cost of a lead time (predicting t + lead), moderate turbulence not fitted on",
            ["lead (ms)", "order", *(f"fit {d} (%)" for d in EXCITED)],
            [
                [f"{1e3 * row['lead_s']:.0f}", row["order"]]
                + [f"{row['fit_percent'][d]:.2f}" for d in EXCITED]
                for row in lead_cost
            ],
        )
    )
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
        "predictor fitted on turbulence has not seen loads concentrated at points.",
        *_variant_notes(
            variants,
            predictor.order_,
            next(
                (v["voltages"] for v in comparison if v["case"] == "moderate turbulence"),
                None,
            ),
        ),
        _input_note(comparison),
        "Lead time (predicting t + lead, to cover an actuator's latency), fit on moderate "
        "turbulence: "
        + ", ".join(
            f"{1e3 * row['lead_s']:.0f} ms: "
            + "/".join(f"{row['fit_percent'][d]:.1f}" for d in EXCITED)
            + " %"
            for row in lead_cost
        )
        + " (z/rx/ry; each lead has its own identified model and order). The fuselage "
        "responds to the wing strain through its own dynamics, so a short lead costs little; "
        "the cost grows with the lead as the turbulence's future becomes unknowable.",
        "Static Chapter 5 cases (thesis Figs. 49-52): the deflection rebuilt from 30 patches per "
        "wing is within "
        + ", ".join(
            f"{case['title']}: "
            f"{100 * max(case[w]['max_error_relative'] for w in ('right', 'left')):.3f} %"
            for case in static.values()
        )
        + " of the FE deflection (root frame on the elastic supports, where the patches cannot "
        "see the fuselage's heave and roll).",
    ]
    return result


def _input_note(comparison: list[dict[str, Any]]) -> str:
    """The recommendation on the predictor's inputs, with the numbers behind it."""
    differences = [
        row["rebuilt_deflections"][dof] - value
        for row in comparison
        for dof, value in row["voltages"].items()
    ]
    return (
        "Inputs: the rebuilt deflections are a fixed linear map of the voltages (running sums "
        "along each wing), so they carry the same information. Identified from them, the "
        "predictor's fits differ from the voltage-fed predictor's by "
        f"{min(differences):+.2f} to {max(differences):+.2f} percentage points over the "
        "validation records and DOF (table above): no consistent gain. Recommended: the "
        "voltages. They need no reconstruction on board and no boundary assumption, and each "
        "channel keeps its own noise, where the running sums correlate it along the span; "
        "rebuilt deflections are for people to look at."
    )


def _fits(
    predictor: FuselagePredictor, voltages: np.ndarray, truth: np.ndarray
) -> dict[str, float]:
    """Fit (%) per moved DOF (of z, rx, ry) of a predictor on one record."""
    moved = np.sqrt(np.mean(truth**2, axis=0)) > 1e-9
    values = fit_percent(truth[:, moved], predictor.predict(voltages)[:, moved])
    names = [d for d, m in zip(EXCITED, moved, strict=True) if m]
    return {d: float(v) for d, v in zip(names, values, strict=True)}


def _variants(
    records: dict[str, tuple[str, np.ndarray, np.ndarray]],
    raw: dict[str, tuple[np.ndarray, int]],
    measure: Callable[[np.ndarray, int, float], np.ndarray],
    fit_variant: Callable[..., FuselagePredictor],
    fly: Callable[..., tuple[np.ndarray, np.ndarray]],
    index: list[int],
    columns: list[int],
    n_samples: int,
    n: int,
) -> dict[str, Any]:
    """Three alternatives to the chosen design, each fitted and validated (full run only).

    - the singular-value order criterion instead of held-out fit;
    - training on turbulence plus random forces at the ten thesis load points (so the
      predictor sees point loads), validated on every record;
    - a faster high-pass (tau = 2 s) in the measurement chain.
    """
    _, train_v, train_f = records["training: moderate turbulence"]
    _, check_v, check_f = records["moderate turbulence"]
    out: dict[str, Any] = {}
    by_sv = fit_variant(train_v, criterion=OrderCriterion.SINGULAR_VALUES)
    out["singular_value_order"] = {
        "order": by_sv.order_,
        "moderate_turbulence_fit_percent": _fits(by_sv, check_v, check_f[:, index]),
    }
    rng = np.random.default_rng(11)
    forces = np.zeros((4 * n_samples, 2 * n))
    forces[:, columns] = 5.0 * rng.standard_normal((4 * n_samples, len(columns)))
    point_v, point_f = fly(forces, 12)
    mixed = fit_variant([train_v, point_v], outputs=[train_f[:, index], point_f[:, index]])
    out["trained_with_point_forces"] = {
        "order": mixed.order_,
        "fit_percent": {
            name: _fits(mixed, voltages, fuselage[:, index])
            for name, (_, voltages, fuselage) in records.items()
            if not name.startswith("training")
        },
    }
    slow = 2.0
    train_raw, train_seed = raw["training: moderate turbulence"]
    check_raw, check_seed = raw["moderate turbulence"]
    fast = fit_variant(measure(train_raw, train_seed, slow))
    out["high_pass_tau_2_s"] = {
        "order": fast.order_,
        "moderate_turbulence_fit_percent": _fits(
            fast, measure(check_raw, check_seed, slow), check_f[:, index]
        ),
    }
    return out


def _variant_notes(
    variants: dict[str, Any], order: int, base: dict[str, float] | None = None
) -> list[str]:
    """Notes on the design alternatives, from their computed numbers (none in --quick).

    ``base`` is the chosen predictor's fit on moderate turbulence, for comparison.
    """
    if not variants:
        return [
            f"The predictor's order ({order}) is chosen by held-out simulation fit. The full run "
            "(without --quick) also fits the singular-value order, a predictor trained with "
            "point forces, and a faster high-pass, and reports them here."
        ]

    def fits(values: dict[str, float]) -> str:
        return ", ".join(f"{k} {v:.1f} %" for k, v in values.items())

    sv, mixed, fast = (
        variants["singular_value_order"],
        variants["trained_with_point_forces"],
        variants["high_pass_tau_2_s"],
    )
    reference = f" (order {order}: {fits(base)})" if base else ""
    change = (
        max(abs(fast["moderate_turbulence_fit_percent"][k] - v) for k, v in base.items())
        if base
        else float("nan")
    )
    return [
        f"The predictor's order ({order}) is chosen by held-out simulation fit. The "
        f"singular-value criterion picks order {sv['order']}, which on moderate turbulence "
        f"validates at {fits(sv['moderate_turbulence_fit_percent'])}{reference}.",
        "Trained on turbulence plus random forces at the ten load points (order "
        f"{mixed['order']}), the predictor validates at: "
        + "; ".join(f"{case}: {fits(values)}" for case, values in mixed["fit_percent"].items())
        + ". Seeing point loads in training helps the sine and costs some turbulence accuracy; "
        "a step's static part stays invisible behind the high-pass.",
        f"A faster high-pass (tau = 2 s instead of {TAU_S:g} s) changes the moderate-turbulence "
        f"fits by at most {change:.1f} percentage points ({fits(fast['moderate_turbulence_fit_percent'])}): "
        "a linear high-pass on the inputs is dynamics the identified model can absorb.",
    ]
