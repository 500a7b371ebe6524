"""``FreeFlight``: the free-flying aircraft in turbulence, with its wing patches and an IMU.

An aircraft in free flight (:class:`~fusevib.structure.aircraft.AircraftConfig` with
``supports.kind`` :attr:`~fusevib.structure.aircraft.SupportKind.FLIGHT` and its trimmed
``flight``) is linearised by :func:`fusevib.flight.aircraft.flying_aircraft`: one continuous
state space from the gust ``u, v, w, p`` (the turbulence generator's channels, m/s and rad/s)
to the fuselage's motion relative to the trimmed flight path (displacements, rates and
accelerations of its six DOF) and, as extra outputs linear in the FE displacements, the
open-circuit voltages of the sensors on the wings:

- the flap-bending PVDF patches of the thesis (:func:`~fusevib.sensing.piezo.wing_patch_voltages`,
  one :class:`~fusevib.sensing.piezo.PatchLayout` per wing, mirrored), ``V_R<i>``, ``V_L<i>``;
- optionally chordwise-bending patches on the leading and trailing edges
  (:func:`~fusevib.sensing.piezo.wing_chordwise_voltages`), ``V_RLE<i>``, ``V_RTE<i>``,
  ``V_LLE<i>``, ``V_LTE<i>``;
- optionally a root bending-moment gauge on each tail (:class:`~fusevib.sensing.tail_gauge.TailGauges`),
  ``M_HT``, ``M_VT`` (N m), each tail's load from the flying model times its moment arm, each
  through its own DC-coupled chain (noise relative to its own signal);
- optionally a fuselage IMU (:class:`~fusevib.sensing.imu.Imu`), whose ideal readings are a
  matrix times the fuselage outputs (:meth:`~fusevib.sensing.imu.Imu.readings_matrix`).

:meth:`FreeFlight.fly` draws the turbulence, simulates the system and records the sensors: the
patch voltages through the measurement chain (high-pass, gain, noise relative to each group's
own voltages, flap and chordwise apart, as each group has its own amplifiers), each tail gauge
through its own DC-coupled chain, the IMU with its datasheet noise and bias.

Simulation. The system is discretised exactly for gusts held over each sample (zero-order hold,
``Phi = expm(A dt)``, :func:`fusevib.analysis.transient.discretize`), then run by
:func:`run_discrete`, the recursion ``x[k+1] = Phi x[k] + Gamma u[k]`` itself. A free
aircraft's state matrix has eigenvalues at (or within rounding of) zero, the position and
heading that nothing restores, in Jordan blocks, and the unsteady strips' lag states bring
hundreds of nearly repeated poles: the eigenvectors are too ill-conditioned for the modal scans
of :mod:`fusevib.core.recursion` to stay within 1e-10 of the exact response (with the neutral
states split off by an ordered Schur form first, the scan still lost 2e-7 of a channel's peak
on the 314-state default aircraft), while the plain recursion is exact
to rounding and, for a few hundred states, as fast: 0.6 s of CPU for 12,001 samples of that
aircraft's 92 outputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from fusevib.analysis.transient import Hold, discretize
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.fuselage import FUSELAGE_DOFS, FUSELAGE_FE_LABELS, FUSELAGE_UNITS
from fusevib.core.memory import check_memory
from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray, as_count, as_enum, as_scalar, as_signal_array
from fusevib.loads.disturbance import Turbulence
from fusevib.loads.turbulence import Severity, SpectrumModel
from fusevib.scenario.flight import default_patches
from fusevib.sensing.electronics import MeasurementChain
from fusevib.sensing.imu import Imu
from fusevib.sensing.piezo import (
    ChordEdge,
    PatchLayout,
    chordwise_layout,
    wing_chordwise_voltages,
    wing_patch_voltages,
)
from fusevib.sensing.tail_gauge import TailGauges
from fusevib.structure.aircraft import AircraftConfig, FlightCondition, SupportKind
from fusevib.structure.fe.wing_fields import WingSide

#: The gust inputs of the flying aircraft, the turbulence generator's channels.
GUST_INPUTS = ("u", "v", "w", "p")
#: The fuselage's rates and accelerations, as records name them (m/s, rad/s; m/s^2, rad/s^2).
RATE_NAMES = tuple(f"d{dof}" for dof in FUSELAGE_DOFS)
RATE_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
ACCELERATION_NAMES = tuple(f"dd{dof}" for dof in FUSELAGE_DOFS)
ACCELERATION_UNITS = ("m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2")
#: The charge amplifier of the thesis's set-up (10 s high-pass) and noise 40 dB below.
DEFAULT_CHAIN = MeasurementChain(time_constant_s=10.0, snr_db=40.0)
#: Samples per block of the recursion: the forcing and the outputs of a block are one product.
BLOCK_SAMPLES = 4096
#: Copies of a flight's outputs alive at its peak (the simulation's, the record's, the chain's).
COPIES_PER_VALUE = 4


def _fuselage_outputs() -> tuple[str, ...]:
    labels = FUSELAGE_FE_LABELS
    return (*labels, *(f"d{name}" for name in labels), *(f"dd{name}" for name in labels))


# --------------------------------------------------------------------------- simulation
def run_discrete(model: StateSpaceModel, inputs: FloatArray) -> FloatArray:
    """Return a discrete model's outputs from rest: ``x[k+1] = A x[k] + B u[k]``, ``y = C x + D u``.

    The recursion itself, one matrix-vector product per sample (see the module docstring):
    exact for any ``A``, neutral eigenvalues, Jordan blocks and ill-conditioned eigenvectors
    included. The forcing ``B u`` and the outputs are matrix products over blocks of
    :data:`BLOCK_SAMPLES` samples, so only one block of states is held.

    Parameters
    ----------
    model : StateSpaceModel
        Discrete-time model.
    inputs : ndarray, shape (n_samples, n_inputs)
        Input samples, time first.

    Returns
    -------
    ndarray, shape (n_samples, n_outputs)
    """
    if not model.is_discrete or model.dt is None:
        raise ValidationError("model: expected a discrete-time model (dt set), got continuous")
    u = as_signal_array(inputs, "inputs", n_channels=model.n_inputs)
    y: FloatArray = u @ model.D.T
    n = model.n_states
    if n == 0:
        return y
    A, B, C = model.A, model.B, model.C
    x = np.zeros(n)
    states = np.empty((min(BLOCK_SAMPLES, u.shape[0]), n))
    with np.errstate(over="ignore", invalid="ignore"):
        for start in range(0, u.shape[0], BLOCK_SAMPLES):
            forcing = u[start : start + BLOCK_SAMPLES] @ B.T
            count = forcing.shape[0]
            for k in range(count):
                states[k] = x
                x = A @ x + forcing[k]
            y[start : start + count] += states[:count] @ C.T
    if not np.isfinite(y).all():
        raise ModelError("model: the response overflows (an unstable model or inputs too large)")
    return y


# --------------------------------------------------------------------------- the record
@dataclass(frozen=True, eq=False)
class FreeFlightRecord:
    """The signals of one free flight, sampled together.

    Attributes
    ----------
    sensors : TimeSignals
        The recorded sensors: patch voltages (V) after the chain, IMU readings (m/s^2, rad/s).
    open_circuit : TimeSignals
        The same channels before the electronics and the noise: the ideal values.
    fuselage : TimeSignals
        ``x, y, z`` (m) and ``rx, ry, rz`` (rad) relative to the trimmed flight path.
    rates : TimeSignals
        ``dx .. drz`` (m/s, rad/s).
    accelerations : TimeSignals
        ``ddx .. ddrz`` (m/s^2, rad/s^2).
    disturbance : TimeSignals
        The gust ``u, v, w`` (m/s) and ``p`` (rad/s) that drove it.
    attributes : dict
        The flight's settings.
    """

    sensors: TimeSignals
    open_circuit: TimeSignals
    fuselage: TimeSignals
    rates: TimeSignals
    accelerations: TimeSignals
    disturbance: TimeSignals
    attributes: dict[str, Any] = field(default_factory=dict)

    @property
    def dt(self) -> float:
        """Sample time (s)."""
        return self.sensors.dt

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return self.sensors.n_samples

    def channels(self, names: tuple[str, ...] | list[str]) -> TimeSignals:
        """Return the named channels, from whichever motion or sensor group holds them.

        Parameters
        ----------
        names : sequence of str
            E.g. ``("ddx", "ddy", "ddz", "drx", "dry", "drz")``, or sensor names.

        Returns
        -------
        TimeSignals
        """
        groups = (self.fuselage, self.rates, self.accelerations, self.sensors)
        columns, units = [], []
        for name in names:
            group = next((g for g in groups if name in g.names), None)
            if group is None:
                raise ValidationError(
                    f"names: no channel {name!r}; expected fuselage DOFs {FUSELAGE_DOFS}, "
                    f"rates {RATE_NAMES}, accelerations {ACCELERATION_NAMES} or sensors"
                )
            columns.append(group.channel(name))
            units.append(group.units[group.names.index(name)])
        return TimeSignals(self.sensors.time, np.column_stack(columns), tuple(names), tuple(units))


# --------------------------------------------------------------------------- the scenario
@dataclass(frozen=True, eq=False)
class FreeFlight:
    """A flying aircraft with wing patches (and optionally an IMU): fly it through turbulence.

    Parameters
    ----------
    aircraft : AircraftConfig
        ``supports.kind`` FLIGHT, with ``flight`` set (e.g. ``fusevib/io/flight.toml``).
    layout : PatchLayout, optional
        The flap-bending patches on one wing (m from its root); the other wing carries the
        mirror image. Default: one per wing element, tiling the span, on the wing's thickness.
    chordwise : PatchLayout, optional
        Span positions of chordwise-bending patches on one wing: a leading- and a
        trailing-edge patch at each (mirrored); their lever arm comes from the chord
        (:func:`~fusevib.sensing.piezo.chordwise_layout`). None: no such patches.
    tail_gauges : TailGauges, optional
        A root bending-moment gauge on each tail. None: none.
    imu : Imu, optional
        A fuselage IMU. None: none.
    chain : MeasurementChain, default :data:`DEFAULT_CHAIN`
        The electronics after each patch; its seed is replaced by each flight's.
    n_modes : int, default 30
        Structural modes of the flying aircraft's model, its six rigid-body modes included
        (at least 6).

    Examples
    --------
    >>> aircraft = read_aircraft("flight.toml")                       # doctest: +SKIP
    >>> flight = FreeFlight(aircraft, imu=Imu())                       # doctest: +SKIP
    >>> record = flight.fly("moderate", duration_s=60.0, dt=0.01, seed=1, lead_in_s=10.0)
    ...                                                                # doctest: +SKIP
    >>> record.channels(["ddz", "drx"])                                # doctest: +SKIP
    """

    aircraft: AircraftConfig
    layout: PatchLayout | None = None
    chordwise: PatchLayout | None = None
    tail_gauges: TailGauges | None = None
    imu: Imu | None = None
    chain: MeasurementChain = field(default_factory=lambda: DEFAULT_CHAIN)
    n_modes: int = 30

    def __post_init__(self) -> None:
        """Check the aircraft (flying), the sensors and ``n_modes``."""
        if not isinstance(self.aircraft, AircraftConfig):
            raise ValidationError(
                f"aircraft: expected an AircraftConfig, got {type(self.aircraft).__name__}"
            )
        if self.aircraft.supports.kind is not SupportKind.FLIGHT or self.aircraft.flight is None:
            raise ValidationError(
                f"aircraft: expected supports.kind 'flight' with a [flight] condition, got "
                f"{self.aircraft.supports.kind.value!r}"
                + ("" if self.aircraft.flight is not None else " and no flight condition")
                + "; for the thesis's elastic supports use fusevib.scenario.Flight"
            )
        for name, kind in (
            ("layout", PatchLayout),
            ("chordwise", PatchLayout),
            ("tail_gauges", TailGauges),
            ("imu", Imu),
        ):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kind):
                raise ValidationError(
                    f"{name}: expected a {kind.__name__} or None, got {type(value).__name__}"
                )
        if not isinstance(self.chain, MeasurementChain):
            raise ValidationError(
                f"chain: expected a MeasurementChain, got {type(self.chain).__name__}"
            )
        # The six rigid-body motions are among the modes: fewer cannot fly.
        as_count(self.n_modes, "n_modes", minimum=6)
        if self.tail_gauges is not None and not self.aircraft.tail_names:
            raise ValidationError(
                "tail_gauges: expected an aircraft with a horizontal tail or a fin to carry "
                "them, got one with neither"
            )

    # ------------------------------------------------------------ sensors
    @cached_property
    def patches(self) -> PatchLayout:
        """The flap-bending patches on one wing (the given layout or one per element)."""
        return self.layout if self.layout is not None else default_patches(self.aircraft)

    @cached_property
    def patch_names(self) -> tuple[str, ...]:
        """Flap patches ``V_R1 .. V_L<n>``, then chordwise ``V_RLE1 .. V_LTE<m>``."""
        flap = tuple(f"V_{s}{k}" for s in "RL" for k in range(1, self.patches.n_patches + 1))
        if self.chordwise is None:
            return flap
        count = self.chordwise.n_patches
        return flap + tuple(
            f"V_{s}{edge.value}{k}" for s in "RL" for edge in ChordEdge for k in range(1, count + 1)
        )

    @cached_property
    def gauge_names(self) -> tuple[str, ...]:
        """The tail gauges' channels, ``M_HT``, ``M_VT`` (those of the tails present)."""
        if self.tail_gauges is None:
            return ()
        return self.tail_gauges.names(self.aircraft.tail_names)

    @cached_property
    def sensor_names(self) -> tuple[str, ...]:
        """Every recorded channel: the patches, the tail gauges, then the IMU's."""
        return self.patch_names + self.gauge_names + (() if self.imu is None else self.imu.names)

    @cached_property
    def flying(self) -> Any:
        """The flying aircraft (:func:`fusevib.flight.aircraft.flying_aircraft`), patches as outputs."""
        from fusevib.flight.aircraft import flying_aircraft
        from fusevib.structure.fe.aircraft_model import build_aircraft

        model = build_aircraft(self.aircraft)
        rows = [wing_patch_voltages(model, side, self.patches) for side in WingSide]
        if self.chordwise is not None:
            edges = chordwise_layout(self.chordwise, self.aircraft.wing.chord)
            rows += [
                wing_chordwise_voltages(model, side, edges, edge)
                for side in WingSide
                for edge in ChordEdge
            ]
        return flying_aircraft(
            self.aircraft,
            n_modes=self.n_modes,
            output_vectors=np.vstack(rows),
            output_names=self.patch_names,
            output_units=("V",) * len(self.patch_names),
        )

    @cached_property
    def system(self) -> StateSpaceModel:
        """Continuous system: gusts in; fuselage (18), patch voltages, gauges, IMU readings out."""
        system: StateSpaceModel = self.flying.system
        if tuple(system.input_names) != ("u_g", "v_g", "w_g", "p_g"):
            raise ValidationError(
                f"aircraft: its flying model's inputs are {system.input_names}; expected "
                "u_g, v_g, w_g, p_g"
            )
        names = list(system.output_names)
        rows = [names.index(name) for name in (*_fuselage_outputs(), *self.patch_names)]
        C, D = system.C[rows], system.D[rows]
        units = [system.output_units[k] for k in rows]
        out = list(_fuselage_outputs()) + list(self.patch_names)
        if self.tail_gauges is not None:
            loads = [names.index(f"N.{tail}") for tail in self.aircraft.tail_names]
            arms = self.tail_gauges.moment_arms_m(self.aircraft, self.aircraft.tail_names)[:, None]
            C = np.vstack([C, arms * system.C[loads]])
            D = np.vstack([D, arms * system.D[loads]])
            out += self.gauge_names
            units += ["N m"] * len(self.gauge_names)
        if self.imu is not None:
            M = self.imu.readings_matrix(self._condition.gravity_m_s2, self._trim_attitude())
            C = np.vstack([C, M @ C[:18]])
            D = np.vstack([D, M @ D[:18]])
            out += self.imu.names
            units += self.imu.units
        return system.replace(C=C, D=D, output_names=tuple(out), output_units=tuple(units))

    @property
    def _condition(self) -> FlightCondition:
        """The aircraft's flight condition, which construction checked is there."""
        flight = self.aircraft.flight
        if flight is None:
            raise ValidationError("aircraft: expected a [flight] condition, got none")
        return flight

    def _trim_attitude(self) -> tuple[float, float, float]:
        """Return the fuselage's attitude at trim (rad): level.

        The flying aircraft's trim angle of attack is each surface's rigging incidence
        relative to the flight path (:mod:`fusevib.flight.aircraft`): the structure, and the
        IMU strapped to it, are not rotated at trim.
        """
        return (0.0, 0.0, 0.0)

    @cached_property
    def _discrete(self) -> dict[float, StateSpaceModel]:
        return {}

    def discrete_system(self, dt: float) -> StateSpaceModel:
        """Return :attr:`system` discretised exactly for gusts held over each sample (ZOH).

        Parameters
        ----------
        dt : float
            Sample time (s); each one is computed once and kept.

        Returns
        -------
        StateSpaceModel
        """
        step = as_scalar(dt, "dt", positive=True, unit="s")
        if step not in self._discrete:
            self._discrete[step] = discretize(self.system, step, Hold.ZOH)
        return self._discrete[step]

    # ------------------------------------------------------------ flying
    def fly(
        self,
        severity: Severity | str = Severity.MODERATE,
        *,
        duration_s: float,
        dt: float,
        seed: int,
        noise_seed: int | None = None,
        model: SpectrumModel | str = SpectrumModel.DRYDEN,
        lead_in_s: float = 0.0,
    ) -> FreeFlightRecord:
        """Fly through seeded turbulence from trim: sensors and the fuselage's motion.

        The aircraft starts at trim, at rest relative to its flight path, and the turbulence
        from its stationary distribution: at the first sample the gust is already there, as if
        the aircraft had flown into it at once, and the response starts with that transient.
        ``lead_in_s`` flies that long before the record starts and drops it (the electronics
        run through it too), so that the record sees the aircraft already in the turbulence.

        Parameters
        ----------
        severity : Severity or str, default MODERATE
            Light, moderate or severe low-altitude turbulence (MIL-F-8785C) at the aircraft's
            flight condition (its altitude must be 3.048 m to 304.8 m).
        duration_s, dt : float
            Record length and sample time (s).
        seed : int
            Seed of the turbulence; the sensor noise's unless ``noise_seed`` is given.
        noise_seed : int, optional
            Seed of the sensor noise (non-negative).
        model : SpectrumModel or str, default DRYDEN
            Dryden or von Karman spectra.
        lead_in_s : float, default 0
            Flight before the record (s), rounded to whole samples and left out of it.

        Returns
        -------
        FreeFlightRecord
            Time from 0 at the record's first sample.
        """
        seed = as_count(seed, "seed")
        noise = seed if noise_seed is None else as_count(noise_seed, "noise_seed")
        severity = as_enum(severity, Severity, "severity")
        spectra = as_enum(model, SpectrumModel, "model")
        T = as_scalar(duration_s, "duration_s", positive=True, unit="s")
        step = as_scalar(dt, "dt", positive=True, unit="s")
        if step > T:
            raise ValidationError(f"dt: expected at most the duration ({T} s), got {step} s")
        n_lead = round(as_scalar(lead_in_s, "lead_in_s", nonnegative=True, unit="s") / step)
        n_samples = math.floor(T / step + 1e-9) + 1 + n_lead
        system = self.system
        per_sample = 6 + len(GUST_INPUTS) + COPIES_PER_VALUE * system.n_outputs
        check_memory(
            8.0 * per_sample * n_samples + 8.0 * system.n_states**2 * 8,
            f"duration_s, dt: {n_samples} samples of {system.n_outputs} outputs",
            advice="a larger dt or a shorter duration_s",
        )
        flight = self._condition
        wing = self.aircraft.wing
        gust = Turbulence(severity, spectra).sample(
            altitude_m=flight.altitude_m,
            airspeed_m_s=flight.airspeed_m_s,
            wingspan_m=self.aircraft.fuselage.width + 2.0 * wing.semi_span,
            duration_s=T + n_lead * step,
            dt=step,
            seed=seed,
        )
        values = gust.select(GUST_INPUTS).values
        y = run_discrete(self.discrete_system(step), values)
        n_flap = 2 * self.patches.n_patches
        n_patch = len(self.patch_names)
        n_gauge = n_patch + len(self.gauge_names)
        ideal = y[:, 18:]
        recorded = np.empty_like(ideal)
        groups = [(0, n_flap, self.chain)]
        if n_patch > n_flap:
            groups.append((n_flap, n_patch, self.chain))
        if self.tail_gauges is not None:  # each bridge has its own amplifier and noise
            groups += [(k, k + 1, self.tail_gauges.chain) for k in range(n_patch, n_gauge)]
        for j, (a, b, electronics) in enumerate(groups):
            chain = replace(
                electronics,
                seed=int(np.random.SeedSequence([noise, 0x9A7, j]).generate_state(1)[0] >> 1),
            )
            recorded[:, a:b] = chain.apply(ideal[:, a:b], step)
        if self.imu is not None:
            recorded[:, n_gauge:] = self.imu.measure(ideal[:, n_gauge:], step, seed=noise)
        y, ideal, recorded = y[n_lead:], ideal[n_lead:], recorded[n_lead:]
        time = step * np.arange(y.shape[0], dtype=float)
        gust = TimeSignals(time, values[n_lead:], GUST_INPUTS, ("m/s", "m/s", "m/s", "rad/s"))
        units = self.system.output_units[18:]
        return FreeFlightRecord(
            sensors=TimeSignals(time, recorded, self.sensor_names, units),
            open_circuit=TimeSignals(time, ideal, self.sensor_names, units),
            fuselage=TimeSignals(time, y[:, :6], FUSELAGE_DOFS, FUSELAGE_UNITS),
            rates=TimeSignals(time, y[:, 6:12], RATE_NAMES, RATE_UNITS),
            accelerations=TimeSignals(time, y[:, 12:18], ACCELERATION_NAMES, ACCELERATION_UNITS),
            disturbance=gust,
            attributes={
                "configuration": "flight",
                "airspeed_m_s": float(flight.airspeed_m_s),
                "altitude_m": float(flight.altitude_m),
                "severity": severity.value,
                "spectrum": spectra.value,
                "seed": seed,
                "noise_seed": noise,
                "n_modes": int(self.n_modes),
                "lead_in_s": n_lead * step,
            },
        )
