"""Beyond the thesis: the default UAV in free flight, its gust response, flutter and prediction.

The aircraft is ``fusevib/io/flight.toml`` (the default UAV with a horizontal tail and a fin,
trimmed in level flight at 25 m/s and 100 m), linearised by
:func:`fusevib.flight.aircraft.flying_aircraft` (unsteady strips on the wings, quasi-steady
tails, gusts u, v, w, p) and flown by :class:`~fusevib.scenario.free_flight.FreeFlight`:

1. its flight modes (:meth:`~fusevib.flight.aircraft.FlyingAircraft.flight_modes`);
2. its gust response in light and moderate Dryden turbulence on all six fuselage DOF;
3. its flutter boundary: the p method over a speed sweep
   (:func:`fusevib.flight.flutter.flight_flutter_sweep`: the flying aircraft's state matrix,
   re-trimmed at each speed);
4. the predictor: fitted on one moderate-turbulence record, validated on records of other seeds
   in light and moderate turbulence, with every sensor set of :data:`SENSOR_SETS`.

**What is predicted.** A free aircraft's displacements relative to its flight path are
neutrally stable (nothing restores its position or heading; the spiral mode even diverges), so
a fit on them measures a drift, not a vibration. The six quantities are those a payload on the
fuselage's reference point feels: the **specific force** along x, y, z (m/s^2: the acceleration
less gravity, an accelerometer's reading, so the 1 g of level flight and the lean of a steady
banked turn are not counted as load: ``f = a + theta x g0``, with ``g0 = (0, 0, -g)``, i.e.
``f_x = a_x - g ry``, ``f_y = a_y + g rx``, ``f_z = a_z``) and the **angular rates** about x, y,
z (rad/s: what a pointing payload must reject). The metrics key them by DOF: ``x, y, z`` are the
specific forces, ``rx, ry, rz`` the rates.

Sensors: the 60 flap-bending patches (one per element, the thesis's) through the 10 s charge
amplifier and noise 40 dB below their voltages; chordwise-bending patches along the span
(:data:`CHORDWISE_SPAN_M`, leading and trailing edge, both wings: in-plane loads, which the flap
patches cannot see), through the same chain with their own noise; a root bending-moment gauge
on each tail (:class:`~fusevib.sensing.tail_gauge.TailGauges`: the tails' loads, which no wing
sensor sees), DC-coupled, noise 40 dB below their signal; a fuselage IMU at the reference point
(:class:`~fusevib.sensing.imu.Imu`, ADIS16470 noise and bias), whole or its gyros alone.

**What strain can and cannot see.** A strain sensor reads a load, and the aircraft's loads are
its mass times its accelerations (Newton): the aerodynamic force is ``m f``, the specific force
itself, so the wing and tail sensors see ``f`` as far as they see the loads (the fuselage's own
side force, for one, none of them sees). A rate shows only through the loads it
makes: a pitch rate through the tail's angle of attack and the load factor, the roll and yaw
rates least, since rolling with a p gust or weathercocking into a v gust the aircraft turns
with the air and strains nothing. Strain alone cannot predict those rates; gyros can. The
chapter shows it with the sensor sets.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from functools import cache
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.core.signals import TimeSignals
from fusevib.flight.flutter import flight_flutter_sweep
from fusevib.identification.estimator import OrderLimitWarning, SubspaceID
from fusevib.identification.subspace import StabilityWarning
from fusevib.io.aircraft_file import read_aircraft
from fusevib.loads.turbulence import Severity
from fusevib.prediction import FuselagePredictor
from fusevib.report.chapter_result import ChapterResult
from fusevib.report.in_flight_figures import add_figures
from fusevib.report.in_flight_notes import add_tables, notes
from fusevib.scenario.free_flight import FreeFlight, FreeFlightRecord
from fusevib.sensing.imu import Imu
from fusevib.sensing.piezo import PatchLayout
from fusevib.sensing.tail_gauge import TailGauges
from fusevib.structure.aircraft import AircraftConfig

#: Sample time of the flights and the predictor (s): 100 Hz.
DT_S = 0.01
#: Flight before each record starts (s), left out: the aircraft is already in the turbulence
#: (the start-up transient of a gust field switched on at once has died out: the Dutch roll's
#: decays in 1 / (zeta omega) = 0.8 s, the phugoid's in 13 s).
LEAD_IN_S = 10.0
#: The six predicted quantities, keyed by DOF, and what each is.
DOFS = ("x", "y", "z", "rx", "ry", "rz")
QUANTITIES = {
    "x": "specific force along x (m/s^2)",
    "y": "specific force along y (m/s^2)",
    "z": "specific force along z (m/s^2)",
    "rx": "angular rate about x (rad/s)",
    "ry": "angular rate about y (rad/s)",
    "rz": "angular rate about z (rad/s)",
}
#: Span positions of the chordwise patches on each wing (m from the root): four along the span.
CHORDWISE_SPAN_M = (0.0, 0.4, 0.8, 1.2, 1.6)
#: The sensor sets compared, by name: groups of :func:`sensor_channels` joined by ``+``.
SENSOR_SETS = (
    "flap",
    "flap+chordwise",
    "flap+chordwise+tails",
    "flap+chordwise+tails+gyros",
    "imu",
    "flap+chordwise+tails+imu",
)
#: The sensor set whose validation rows go to ``predictor.validation``: every sensor.
CHOSEN_SET = "flap+chordwise+tails+imu"
#: The predictor's largest state order (the order itself is chosen on held-out training data,
#: the estimator's default) and its (past = future) horizon in samples.
MAX_ORDER, HORIZON = 20, 10
#: The validation target (%): on each DOF of every record not trained on.
TARGET_FIT_PERCENT = 90.0
#: The root of every seed of the chapter (issue 18), and the roles mixed into it.
CHAPTER_SEED = 18
ROLE_TRAINING, ROLE_VALIDATION = 1, 2
#: Leads of the lead-time study (samples; full run only) and the sets it compares.
LEADS = (5,)
LEAD_SETS = ("imu", CHOSEN_SET)
#: The speed sweep of the flutter study (m/s): from, to.
SWEEP_M_S = (12.0, 80.0)


def flight_aircraft() -> AircraftConfig:
    """Return the aircraft of the chapter: ``fusevib/io/flight.toml``."""
    return read_aircraft(Path(str(files("fusevib.io") / "flight.toml")))


def seeds(role: int, index: int) -> tuple[int, int]:
    """Return the turbulence and noise seeds of one record (31 bits each)."""
    state = np.random.SeedSequence([CHAPTER_SEED, role, index]).generate_state(2)
    return int(state[0] >> 1), int(state[1] >> 1)


@cache
def free_flight() -> FreeFlight:
    """Return the chapter's flight: every sensor on board (the sets select from them)."""
    edges = np.asarray(CHORDWISE_SPAN_M)
    films = PatchLayout.uniform(float(edges[0]), float(edges[-1]), edges.size - 1, h_b=1.0)
    return FreeFlight(flight_aircraft(), chordwise=films, tail_gauges=TailGauges(), imu=Imu())


def sensor_channels(flight: FreeFlight, name: str) -> tuple[str, ...]:
    """Return the channels of one sensor set of :data:`SENSOR_SETS`.

    The groups: ``flap``, ``chordwise`` (patches), ``tails`` (root gauges), ``imu`` (all six
    channels) and ``gyros`` (the IMU's three angular rates).
    """
    n_flap = 2 * flight.patches.n_patches  # the flap patches come first
    flap, chordwise = flight.patch_names[:n_flap], flight.patch_names[n_flap:]
    imu: tuple[str, ...] = ()
    gyros: tuple[str, ...] = ()
    if flight.imu is not None:
        imu = flight.imu.names
        gyros = tuple(c for c, u in zip(imu, flight.imu.units, strict=True) if u == "rad/s")
    parts = {
        "flap": flap,
        "chordwise": chordwise,
        "tails": flight.gauge_names,
        "imu": imu,
        "gyros": gyros,
    }
    return tuple(c for part in name.split("+") for c in parts[part])


def payload_motion(record: FreeFlightRecord, gravity_m_s2: float) -> TimeSignals:
    """Return the six predicted quantities of a record (see the module docstring), named by DOF."""
    a = record.accelerations.values
    theta = record.fuselage.values
    rates = record.rates.values
    values = np.column_stack(
        [
            a[:, 0] - gravity_m_s2 * theta[:, 4],
            a[:, 1] + gravity_m_s2 * theta[:, 3],
            a[:, 2],
            rates[:, 3:],
        ]
    )
    units = ("m/s^2",) * 3 + ("rad/s",) * 3
    return TimeSignals(record.sensors.time, values, DOFS, units)


def _rms(values: np.ndarray) -> list[float]:
    return [float(v) for v in np.sqrt(np.mean(values**2, axis=0))]


def _modes(flight: FreeFlight) -> list[dict[str, Any]]:
    return [
        {
            "mode": mode.name,
            "eigenvalue_real_per_s": float(mode.eigenvalue.real),
            "eigenvalue_imag_rad_s": float(mode.eigenvalue.imag),
            "natural_frequency_hz": float(mode.natural_frequency_hz),
            "damped_frequency_hz": float(mode.damped_frequency_hz),
            "damping_ratio": float(mode.damping_ratio),
            "time_constant_s": None
            if mode.time_constant_s is None
            else float(mode.time_constant_s),
        }
        for mode in flight.flying.flight_modes()
    ]


def _flutter(flight: FreeFlight, n_speeds: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run the p-method sweep; return its summary (metrics) and its V-g / V-f data (figures).

    :func:`fusevib.flight.flutter.flight_flutter_sweep`: the elastic modes tracked, the
    aircraft re-trimmed at each speed, a positive real root counted as divergence only when
    it is mostly elastic (not the spiral mode).
    """
    speeds = np.linspace(*SWEEP_M_S, n_speeds)
    flying = flight.flying
    result = flight_flutter_sweep(flying, speeds)
    summary = {
        "speeds_m_s": [float(speeds[0]), float(speeds[-1]), int(n_speeds)],
        "trim_airspeed_m_s": float(flying.airspeed_m_s),
        "flutter_speed_m_s": result.flutter_speed_m_s,
        "flutter_frequency_hz": result.flutter_frequency_hz,
        "flutter_mode": None if result.flutter_mode is None else int(result.flutter_mode) + 1,
        "divergence_speed_m_s": result.divergence_speed_m_s,
        "n_elastic_modes": int(result.eigenvalues.shape[1]),
    }
    data = {
        "speeds_m_s": speeds,
        "frequencies_hz": result.frequencies_hz,
        "damping_ratios": result.damping_ratios,
    }
    return summary, data


def fit_predictor(
    training: FreeFlightRecord, channels: tuple[str, ...], g: float, lead: int = 0
) -> FuselagePredictor:
    """Fit one predictor (order chosen up to :data:`MAX_ORDER`, horizon :data:`HORIZON`).

    The order is the estimator's default choice: the smallest whose simulation fit on the
    last part of the training record is within a tolerance of the best order's (a fixed
    order 20 overfits the strain sets' 60 to 81 inputs: fits on unseen records fall by tens of
    points).

    ``lead`` samples ahead: ``y[k + lead]`` from the sensors up to ``k``.
    """
    estimator = SubspaceID(
        order="auto",
        max_order=MAX_ORDER,
        horizon=HORIZON,
        feedthrough=True,
        noise_model=False,
        stable=True,
    )
    with warnings.catch_warnings():
        # The high-pass puts a pole at z = 1: candidates may reflect it (as in Chapter 5).
        warnings.simplefilter("ignore", StabilityWarning)
        # An order at the cap is recorded in the metrics (``orders`` against ``max_order``).
        warnings.simplefilter("ignore", OrderLimitWarning)
        return FuselagePredictor(estimator=estimator, lead_samples=lead).fit(
            training.sensors.select(channels), payload_motion(training, g)
        )


def run_study(
    *,
    training_s: float,
    test_s: float,
    replicates: int,
    n_speeds: int,
    leads: tuple[int, ...] = (),
    progress: Callable[[str], None],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run the chapter's four parts; return its metrics and the data of its figures."""
    flight = free_flight()
    condition = flight.aircraft.flight
    assert condition is not None
    g = condition.gravity_m_s2
    progress("in flight: flight modes and the flutter sweep")
    modes = _modes(flight)
    flutter, flutter_data = _flutter(flight, n_speeds)
    progress("in flight: turbulence records and the predictor's sensor sets")
    train_seed, train_noise = seeds(ROLE_TRAINING, 0)
    training = flight.fly(
        Severity.MODERATE,
        duration_s=training_s,
        dt=DT_S,
        seed=train_seed,
        noise_seed=train_noise,
        lead_in_s=LEAD_IN_S,
    )
    cases: list[tuple[str, Severity, FreeFlightRecord]] = []
    for k, severity in enumerate((Severity.LIGHT, Severity.MODERATE) * replicates):
        seed, noise = seeds(ROLE_VALIDATION, k)
        record = flight.fly(
            severity, duration_s=test_s, dt=DT_S, seed=seed, noise_seed=noise, lead_in_s=LEAD_IN_S
        )
        cases.append((f"{severity.value} turbulence, seed {seed}", severity, record))
    motion = {name: payload_motion(record, g) for name, _, record in cases}
    rms: dict[str, dict[str, float]] = {}
    for severity in (Severity.LIGHT, Severity.MODERATE):
        values = np.vstack([motion[n].values for n, s, _ in cases if s is severity])
        rms[severity.value] = dict(zip(DOFS, _rms(values), strict=True))
    relative = {
        severity: {
            dof: value / max(values[d] for d in (DOFS[:3] if dof in DOFS[:3] else DOFS[3:]))
            for dof, value in values.items()
        }
        for severity, values in rms.items()
    }
    fits: dict[str, dict[str, dict[str, float]]] = {}
    orders: dict[str, int] = {}
    predicted: dict[str, np.ndarray] = {}
    for name in SENSOR_SETS:
        channels = sensor_channels(flight, name)
        predictor = fit_predictor(training, channels, g)
        orders[name] = int(predictor.order_)
        fits[name] = {
            case: predictor.score_outputs(record.sensors.select(channels), motion[case])
            for case, _, record in cases
        }
        if name == CHOSEN_SET:
            first_moderate = next(c for c, s, _ in cases if s is Severity.MODERATE)
            record = next(r for c, _, r in cases if c == first_moderate)
            predicted["case"] = np.array([first_moderate], dtype=object)
            predicted["truth"] = motion[first_moderate].values
            predicted["prediction"] = predictor.predict(record.sensors.select(channels))
    lead_cost: list[dict[str, Any]] = []
    if leads:
        progress("in flight: the cost of a lead time")
        case, _, record = next(c for c in cases if c[1] is Severity.MODERATE)
        for lead in leads:
            for name in LEAD_SETS:
                channels = sensor_channels(flight, name)
                predictor = fit_predictor(training, channels, g, lead)
                lead_cost.append(
                    {
                        "lead_s": lead * DT_S,
                        "sensors": name,
                        "case": case,
                        "fit_percent": predictor.score_outputs(
                            record.sensors.select(channels), motion[case]
                        ),
                    }
                )
    worst = {
        name: {d: min(f[d] for f in by_case.values()) for d in DOFS}
        for name, by_case in fits.items()
    }
    validation = [
        {
            "case": case,
            "kind": "turbulence",
            "configuration": "flight",
            "sensors": CHOSEN_SET,
            "quantities": QUANTITIES,
            "fit_percent": {d: float(fits[CHOSEN_SET][case][d]) for d in DOFS},
        }
        for case, _, _ in cases
    ]
    metrics = {
        "aircraft": {
            "file": "fusevib/io/flight.toml",
            "airspeed_m_s": float(condition.airspeed_m_s),
            "altitude_m": float(condition.altitude_m),
            "density_kg_m3": float(condition.density_kg_m3),
            "n_states": int(flight.system.n_states),
            "n_modes": int(flight.n_modes),
        },
        "flight_modes": modes,
        "gust_response": {
            "dt_s": DT_S,
            "duration_s": test_s,
            "lead_in_s": LEAD_IN_S,
            "records_per_severity": replicates,
            "quantities": QUANTITIES,
            "rms": rms,
            "rms_relative_to_largest": relative,
        },
        "flutter": flutter,
        "predictor": {
            "max_order": MAX_ORDER,
            "horizon": HORIZON,
            "orders": orders,
            "training": {"severity": "moderate", "duration_s": training_s, "seed": train_seed},
            "test_duration_s": test_s,
            "sensor_sets": {name: len(sensor_channels(flight, name)) for name in SENSOR_SETS},
            "fit_percent": fits,
            "worst_fit_percent": worst,
            "target_fit_percent": TARGET_FIT_PERCENT,
            "chosen_set": CHOSEN_SET,
            "chosen_meets_target": bool(min(worst[CHOSEN_SET].values()) >= TARGET_FIT_PERCENT),
            "lead_time_cost": lead_cost,
        },
        "validation": validation,
    }
    data = {"flutter": flutter_data, "motion": motion, "cases": cases, "prediction": predicted}
    return metrics, data


def run_in_flight(
    figures_dir: Path, *, quick: bool = False, progress: Callable[[str], None] = lambda _: None
) -> ChapterResult:
    """Run the "In flight" chapter: figures (each with its CSV), tables, metrics and notes.

    Parameters
    ----------
    figures_dir : pathlib.Path
        Where the figures (PNG) and their data (CSV) are written.
    quick : bool, default False
        Shorter records, one record per severity, a coarser speed sweep and no lead-time
        study (for tests).
    progress : callable, optional
        Called with one line per step.

    Returns
    -------
    ChapterResult
    """
    metrics, data = run_study(
        training_s=60.0 if quick else 120.0,
        test_s=20.0 if quick else 90.0,
        replicates=1 if quick else 2,
        n_speeds=6 if quick else 30,
        leads=() if quick else LEADS,
        progress=progress,
    )
    result = ChapterResult(metrics=metrics, comparison=[])
    add_figures(result, figures_dir, metrics, data)
    add_tables(result, metrics)
    result.notes = notes(metrics)
    return result
