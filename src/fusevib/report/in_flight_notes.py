"""The "In flight" chapter's tables and notes, from its results (figures: ``in_flight_figures``).

Every number in a note or a table is read from the metrics
:func:`fusevib.report.in_flight.run_study` returns; nothing is typed.
"""

from __future__ import annotations

import math
from typing import Any

from fusevib.report.chapter_result import ChapterResult

DOFS = ("x", "y", "z", "rx", "ry", "rz")
_SET_LABELS = {
    "flap": "60 flap patches",
    "flap+chordwise": "flap + chordwise patches",
    "flap+chordwise+tails": "wing patches + tail gauges",
    "flap+chordwise+tails+gyros": "wing patches + tail gauges + gyros",
    "imu": "IMU alone",
    "flap+chordwise+tails+imu": "every sensor",
}
#: The strain sensors together (the wings' patches and the tails' gauges).
STRAIN_SET = "flap+chordwise+tails"


def label(name: str) -> str:
    """Return how a sensor set is called in the prose."""
    return _SET_LABELS.get(name, name)


# --------------------------------------------------------------------------- tables
def _number(value: float | None, digits: int = 4) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def add_tables(result: ChapterResult, metrics: dict[str, Any]) -> None:
    """Add the flight-mode, gust-response and predictor tables to ``result``."""
    result.tables.append(
        (
            "Flight modes of the default UAV at its trim (eigenvalues of the flying aircraft)",
            ["mode", "natural frequency (Hz)", "damping ratio", "time constant (s)"],
            [
                [
                    m["mode"],
                    _number(m["natural_frequency_hz"]),
                    _number(m["damping_ratio"]),
                    _number(m["time_constant_s"]),
                ]
                for m in metrics["flight_modes"]
            ],
        )
    )
    gust = metrics["gust_response"]
    result.tables.append(
        (
            "Gust response: RMS of the six quantities (specific force m/s^2, rates rad/s), and "
            "relative to the largest of its kind",
            ["turbulence", *DOFS],
            [
                [
                    severity,
                    *(
                        f"{values[d]:.4g} ({gust['rms_relative_to_largest'][severity][d]:.2f})"
                        for d in DOFS
                    ),
                ]
                for severity, values in gust["rms"].items()
            ],
        )
    )
    predictor = metrics["predictor"]
    result.tables.append(
        (
            "Predictor fit (%) on records not trained on, by sensor set (channels) and record",
            ["sensors", "record", *DOFS],
            [
                [
                    f"{label(name)} ({predictor['sensor_sets'][name]})",
                    case,
                    *(f"{fits[d]:.2f}" for d in DOFS),
                ]
                for name, by_case in predictor["fit_percent"].items()
                for case, fits in by_case.items()
            ],
        )
    )
    if predictor["lead_time_cost"]:
        result.tables.append(
            (
                "The cost of a lead time (predicting t + lead), a moderate record not trained on",
                ["lead (ms)", "sensors", *DOFS],
                [
                    [
                        f"{1e3 * row['lead_s']:.0f}",
                        label(row["sensors"]),
                        *(f"{row['fit_percent'][d]:.2f}" for d in DOFS),
                    ]
                    for row in predictor["lead_time_cost"]
                ],
            )
        )


# --------------------------------------------------------------------------- notes
def _fits(values: dict[str, float]) -> str:
    return ", ".join(f"{d} {values[d]:.1f} %" for d in DOFS)


def _gains(gains: dict[str, float]) -> str:
    # ``or 0.0`` turns a rounded -0.0 into 0.0: "+0.0", not "-0.0"
    return ", ".join(f"{d} {round(gains[d], 1) or 0.0:+.1f}" for d in DOFS)


def _with_everything(predictor: dict[str, Any], imu: dict[str, float]) -> str:
    """Say what the strain sensors do to the IMU's worst fits when both are given at once."""
    chosen = predictor["chosen_set"]
    every = predictor["worst_fit_percent"][chosen]
    change = {d: every[d] - imu[d] for d in DOFS}
    lower = [d for d in DOFS if change[d] <= -1.0]
    extra = predictor["sensor_sets"][chosen] - predictor["sensor_sets"]["imu"]
    return (
        f" Adding the {extra} strain channels to the IMU ({label(chosen)}): "
        + _gains(change)
        + " points"
        + (f"; the worst fit of {', '.join(lower)} drops by a point or more" if lower else "")
        + "."
    )


def _effect(gains: dict[str, float]) -> str:
    """Say which worst fits a sensor group raises or lowers by a point or more."""
    helped = [d for d in DOFS if gains[d] >= 1.0]
    hurt = [d for d in DOFS if gains[d] <= -1.0]
    return (
        (f"they raise the worst fit of {', '.join(helped)}" if helped else "they raise none")
        + (f" and lower that of {', '.join(hurt)}" if hurt else "")
        + " by a point or more"
    )


def notes(metrics: dict[str, Any]) -> list[str]:
    """Write the chapter's notes, every number from ``metrics``."""
    modes = {m["mode"]: m for m in metrics["flight_modes"]}
    out: list[str] = []
    parts = []
    for m in metrics["flight_modes"]:
        if m["time_constant_s"] is None:
            parts.append(
                f"{m['mode']} {m['damped_frequency_hz']:.3g} Hz at {m['damping_ratio']:.3g} damping"
            )
        else:
            parts.append(f"{m['mode']} time constant {m['time_constant_s']:.3g} s")
    spiral = modes.get("spiral")
    tau = None if spiral is None else spiral["time_constant_s"]
    drift = ""
    if tau is not None and tau < 0.0:
        drift = (
            f" The spiral mode diverges (its time to double is {math.log(2.0) * -tau:.3g} s): "
            "without an autopilot the aircraft banks away slowly and its heading and position "
            "drift, which is why displacements are not predicted here."
        )
    aircraft = metrics["aircraft"]
    out.append(
        f"Flight modes at the trim ({aircraft['airspeed_m_s']:g} m/s, {aircraft['altitude_m']:g} "
        f"m, {aircraft['n_states']} states): " + "; ".join(parts) + "." + drift
    )
    gust = metrics["gust_response"]
    smallest = {
        s: min(v.items(), key=lambda item: item[1])
        for s, v in gust["rms_relative_to_largest"].items()
    }
    out.append(
        "Every one of the six quantities moves under both severities: the smallest RMS relative to "
        "the largest of its kind (specific forces against specific forces, rates against rates) is "
        + "; ".join(f"{dof} {value:.3f} in {s} turbulence" for s, (dof, value) in smallest.items())
        + ". Moderate over light turbulence scales the RMS by "
        + ", ".join(f"{d} {gust['rms']['moderate'][d] / gust['rms']['light'][d]:.2f}" for d in DOFS)
        + " (the gust intensities double; the records differ)."
    )
    flutter = metrics["flutter"]
    low, high, count = flutter["speeds_m_s"]
    if flutter["flutter_speed_m_s"] is None:
        flutter_text = f"no elastic mode flutters from {low:g} to {high:g} m/s"
    else:
        flutter_text = (
            f"elastic mode {flutter['flutter_mode']} flutters at "
            f"{flutter['flutter_speed_m_s']:.2f} m/s and {flutter['flutter_frequency_hz']:.2f} Hz, "
            f"{flutter['flutter_speed_m_s'] / flutter['trim_airspeed_m_s']:.2f} times the trim speed"
        )
    divergence = (
        f"no elastic divergence up to {high:g} m/s"
        if flutter["divergence_speed_m_s"] is None
        else f"divergence at {flutter['divergence_speed_m_s']:.2f} m/s"
    )
    out.append(
        f"Flutter boundary ({count} speeds from {low:g} to {high:g} m/s, the aircraft re-trimmed "
        f"at each; {flutter['n_elastic_modes']} elastic modes tracked): {flutter_text}; "
        f"{divergence}. A positive real root counts as divergence only when the wing's elastic "
        "states take most part in it: the spiral mode's root is flight mechanics."
    )
    predictor = metrics["predictor"]
    worst = predictor["worst_fit_percent"]
    target = predictor["target_fit_percent"]
    rows = "; ".join(
        f"{label(name)}: {_fits(values)} (lowest {min(values.values()):.1f} %)"
        for name, values in worst.items()
    )
    chosen = predictor["chosen_set"]
    lowest = min(worst[chosen].values())
    out.append(
        f"Predictor (order chosen on held-out training data up to {predictor['max_order']}, "
        f"horizon {predictor['horizon']}, trained on "
        f"{predictor['training']['duration_s']:g} s of moderate turbulence, validated on "
        f"{len(next(iter(predictor['fit_percent'].values())))} records of "
        f"{predictor['test_duration_s']:g} s, light and moderate, other seeds; sensor noise "
        f"throughout). Worst fit per quantity: {rows}. "
        + (
            f"With {label(chosen)} every quantity reaches the {target:g} % target on every record "
            f"(lowest {lowest:.1f} %)."
            if predictor["chosen_meets_target"]
            else f"With {label(chosen)} the lowest fit is {lowest:.1f} %: below the {target:g} % target."
        )
    )
    sets = ("flap", "flap+chordwise", STRAIN_SET, f"{STRAIN_SET}+gyros", "imu")
    if all(name in worst for name in sets):
        flap, chord, strain, gyros, imu = (worst[name] for name in sets)
        chord_gain = {d: chord[d] - flap[d] for d in DOFS}
        tail_gain = {d: strain[d] - chord[d] for d in DOFS}
        out.append(
            "What each sensor adds (worst fits). The flap patches see the wings' lift: vertical "
            f"specific force {flap['z']:.1f} %. The chordwise patches along the span see the "
            "in-plane loads (drag, the lift's tilt, fore-aft and yaw inertia): "
            + _gains(chord_gain)
            + f" points over the flap patches alone; {_effect(chord_gain)}. The tail gauges see "
            "the tails' loads: "
            + _gains(tail_gain)
            + f" points over the wing patches; {_effect(tail_gain)}. The strain sensors together: "
            "specific forces "
            f"x {strain['x']:.1f} %, y {strain['y']:.1f} %, z {strain['z']:.1f} %; rates "
            f"rx {strain['rx']:.1f} %, ry {strain['ry']:.1f} %, rz {strain['rz']:.1f} %. Strain "
            "reads loads, and the loads are the aircraft's mass times its accelerations: a rate "
            "shows only through the loads it makes, and rolling with a p gust or weathercocking "
            "into a v gust the aircraft turns with the air and strains nothing. With the IMU's "
            "gyros added: "
            f"{_fits(gyros)}. The IMU alone: {_fits(imu)}; it measures the predicted quantities "
            "themselves, with its noise and bias, so at zero lead the predictor is a denoising "
            "filter of its readings." + _with_everything(predictor, imu)
        )
    leads = predictor["lead_time_cost"]
    if leads:
        parts = []
        for lead in sorted({row["lead_s"] for row in leads}):
            by_set = {row["sensors"]: row["fit_percent"] for row in leads if row["lead_s"] == lead}
            text = f"{1e3 * lead:.0f} ms: " + ", and ".join(
                f"{label(name)} {_fits(fits)}" for name, fits in by_set.items()
            )
            if "imu" in by_set and len(by_set) > 1:
                best = next(n for n in by_set if n != "imu")
                gain = {d: by_set[best][d] - by_set["imu"][d] for d in DOFS}
                up = [d for d in DOFS if gain[d] >= 1.0]
                text += (
                    f"; the strain sensors add {', '.join(f'{d} {gain[d]:+.1f}' for d in up)} points"
                    if up
                    else "; the strain sensors add less than a point to each"
                )
            parts.append(text)
        out.append(
            "The cost of a lead time (predicting t + lead to cover a mount's latency; "
            f"{leads[0]['case']}): " + "; ".join(parts) + ". At zero lead the IMU reads what is "
            "predicted; ahead of time every set must extrapolate."
        )
    return out
