"""Atmospheric disturbances as a flight meets them: turbulence and discrete gusts.

A disturbance here says *what* the air does (severity, spectrum, gust length); the flight it
meets it in (altitude, airspeed, wing span) completes it. :class:`~fusevib.scenario.Flight`
does that, and so can a user with :meth:`Turbulence.sample` and :meth:`DiscreteGust.sample`.
Both give the gust velocities at the aircraft's reference point as
:class:`~fusevib.core.signals.TimeSignals`, body axes (u forward, v right, w down, m/s; p, q,
r in rad/s), which :func:`fusevib.loads.aero.spanwise_vertical_gust` spreads over the span.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import as_enum, as_scalar
from fusevib.loads.gusts import GustDirection, one_minus_cosine_gust
from fusevib.loads.turbulence import (
    Severity,
    Specification,
    SpectrumModel,
    TurbulenceField,
    generate,
    low_altitude_field,
)


@dataclass(frozen=True)
class Turbulence:
    """Continuous low-altitude turbulence (MIL-F-8785C), Dryden or von Karman.

    Attributes
    ----------
    severity : Severity, default MODERATE
        Light, moderate or severe (the wind at 6 m: 15, 30, 45 kt).
    model : SpectrumModel, default DRYDEN
        Spectrum shape.
    specification : Specification, default MIL_F_8785C
        Document conventions (the turbulence is the same at low altitude).
    """

    severity: Severity = Severity.MODERATE
    model: SpectrumModel = SpectrumModel.DRYDEN
    specification: Specification = Specification.MIL_F_8785C

    def __post_init__(self) -> None:
        """Take the enums by value too (``Turbulence("light")``); name a wrong one."""
        for name, kind in (
            ("severity", Severity),
            ("model", SpectrumModel),
            ("specification", Specification),
        ):
            object.__setattr__(self, name, as_enum(getattr(self, name), kind, name))

    def field(
        self, *, altitude_m: float, airspeed_m_s: float, wingspan_m: float
    ) -> TurbulenceField:
        """Intensities and scale lengths at one flight condition.

        Parameters
        ----------
        altitude_m : float
            Height above ground (m), 3.048 to 304.8.
        airspeed_m_s : float
            True airspeed (m/s).
        wingspan_m : float
            Wing span (m), for the rotational components.

        Returns
        -------
        TurbulenceField
        """
        return low_altitude_field(
            altitude_m,
            airspeed_m_s,
            self.severity,
            wingspan_m=wingspan_m,
            model=self.model,
            specification=self.specification,
        )

    def sample(
        self,
        *,
        altitude_m: float,
        airspeed_m_s: float,
        wingspan_m: float,
        duration_s: float,
        dt: float,
        seed: int,
    ) -> TimeSignals:
        """Draw a seeded realisation: channels u, v, w (m/s) and p, q, r (rad/s).

        Parameters
        ----------
        altitude_m, airspeed_m_s, wingspan_m : float
            The flight condition (m, m/s, m).
        duration_s, dt : float
            Record length and sample time (s); ``floor(duration_s / dt) + 1`` samples from 0.
        seed : int
            Seed of the forming filters' white noise.

        Returns
        -------
        TimeSignals
        """
        field = self.field(altitude_m=altitude_m, airspeed_m_s=airspeed_m_s, wingspan_m=wingspan_m)
        return generate(field, duration_s=duration_s, dt=dt, seed=seed)


@dataclass(frozen=True)
class DiscreteGust:
    """A 1 - cos gust of gradient ``H`` in the CS/FAR 25.341 form, met at ``start_s``.

    Attributes
    ----------
    gradient_length_m : float
        Gust gradient ``H`` (m); the gust is ``2 H`` long.
    amplitude_m_s : float, optional
        Peak gust velocity (m/s, true airspeed); by default the CS 25.341 design value at the
        flight's altitude.
    start_s : float, default 0
        Time the aircraft enters the gust (s).
    direction : GustDirection, default UP
        Up- or down-gust.
    alleviation : float, default 1
        Flight-profile alleviation factor ``F_g`` of the design value.
    """

    gradient_length_m: float
    amplitude_m_s: float | None = None
    start_s: float = 0.0
    direction: GustDirection = GustDirection.UP
    alleviation: float = 1.0

    def __post_init__(self) -> None:
        """Check each field by its own name (m, m/s, s); take the direction by value too."""
        as_scalar(self.gradient_length_m, "gradient_length_m", positive=True, unit="m")
        if self.amplitude_m_s is not None:
            as_scalar(self.amplitude_m_s, "amplitude_m_s", positive=True, unit="m/s")
        as_scalar(self.start_s, "start_s", nonnegative=True, unit="s")
        as_scalar(self.alleviation, "alleviation", positive=True)
        object.__setattr__(self, "direction", as_enum(self.direction, GustDirection, "direction"))

    def sample(
        self, *, altitude_m: float, airspeed_m_s: float, duration_s: float, dt: float
    ) -> TimeSignals:
        """Return the gust as channels w (m/s, positive down) and p (rad/s, zero: it is uniform).

        Parameters
        ----------
        altitude_m, airspeed_m_s : float
            The flight condition (m, m/s): the design amplitude and the gust's duration.
        duration_s, dt : float
            Record length and sample time (s).

        Returns
        -------
        TimeSignals
        """
        if self.start_s >= as_scalar(duration_s, "duration_s", positive=True, unit="s"):
            raise ValidationError(
                f"start_s: the gust starts at {self.start_s} s, after the record's "
                f"{duration_s} s; start it earlier or record longer"
            )
        gust = one_minus_cosine_gust(
            self.gradient_length_m,
            airspeed_m_s,
            duration_s=duration_s,
            dt=dt,
            amplitude_m_s=self.amplitude_m_s,
            altitude_m=altitude_m,
            alleviation=self.alleviation,
            start_s=self.start_s,
            direction=self.direction,
        )
        return TimeSignals(
            gust.time,
            np.column_stack([gust.values[:, 0], np.zeros(gust.n_samples)]),
            ("w", "p"),
            ("m/s", "rad/s"),
        )
