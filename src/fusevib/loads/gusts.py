"""Discrete "1 - cos" gusts, in the form of CS 25.341(a) / FAR 25.341(a).

A gust of gradient distance ``H`` (m, half its length) is met at airspeed ``V``; at a distance
``s = V (t - t0)`` into it the gust velocity is ``U(s) = U_ds / 2 (1 - cos(pi s / H))`` for
``0 <= s <= 2 H``, zero elsewhere. The design amplitude (equivalent airspeed) is
``U_ds = U_ref F_g (H / 107 m)^(1/6)``, where ``U_ref`` is 17.07 m/s EAS at sea level falling
linearly to 13.41 m/s at 4572 m (15,000 ft) and ``F_g`` is the flight-profile alleviation
factor (1 by default: no alleviation). It is converted to true airspeed with the ISA density:
``U_TAS = U_EAS sqrt(rho_0 / rho(h))``. CS-25 asks for ``H`` from 9 m to 107 m; any positive
``H`` is accepted here (small UAVs meet short gusts).
"""

from __future__ import annotations

import enum
import math

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import as_scalar

#: Reference gust velocity (m/s EAS) at sea level and at 4572 m (CS 25.341(a)(5)).
U_REF_SEA_LEVEL = 17.07
U_REF_4572_M = 13.41
ALTITUDE_4572_M = 4572.0
#: ISA troposphere: rho / rho_0 = (1 - 2.25577e-5 h)^4.2559 (h in m).
ISA_LAPSE = 2.25577e-5
ISA_EXPONENT = 4.2559


class GustDirection(enum.Enum):
    """Up-gust or down-gust."""

    UP = "up"
    DOWN = "down"


def isa_density_ratio(altitude_m: float) -> float:
    """``rho(h) / rho_0`` of the ISA troposphere (0 to 11 km)."""
    h = as_scalar(altitude_m, "altitude", nonnegative=True, unit="m")
    if h > 11000.0:
        raise ValidationError(f"altitude: expected at most 11000 m (troposphere), got {h} m")
    return float((1.0 - ISA_LAPSE * h) ** ISA_EXPONENT)


def design_amplitude(gradient_m: float, altitude_m: float = 0.0, alleviation: float = 1.0) -> float:
    """CS 25.341 design gust amplitude ``U_ds`` in true airspeed (m/s)."""
    H = as_scalar(gradient_m, "gradient_length", positive=True, unit="m")
    h = as_scalar(altitude_m, "altitude", nonnegative=True, unit="m")
    F_g = as_scalar(alleviation, "alleviation", positive=True)
    if h > ALTITUDE_4572_M:
        raise ValidationError(
            f"altitude: expected at most {ALTITUDE_4572_M} m for U_ref, got {h} m"
        )
    u_ref = U_REF_SEA_LEVEL + (U_REF_4572_M - U_REF_SEA_LEVEL) * h / ALTITUDE_4572_M
    u_eas = u_ref * F_g * (H / 107.0) ** (1.0 / 6.0)
    return float(u_eas / math.sqrt(isa_density_ratio(h)))


def one_minus_cosine_gust(
    gradient_m: float,
    airspeed_m_s: float,
    *,
    duration_s: float,
    dt: float,
    amplitude_m_s: float | None = None,
    altitude_m: float = 0.0,
    alleviation: float = 1.0,
    start_s: float = 0.0,
    direction: GustDirection = GustDirection.UP,
) -> TimeSignals:
    """Build a 1 - cos gust as a time series of the vertical gust velocity.

    Parameters
    ----------
    gradient_m : float
        Gust gradient distance ``H`` (m); the gust is ``2 H`` long.
    airspeed_m_s : float
        True airspeed (m/s).
    duration_s, dt : float
        Record length and sample time (s).
    amplitude_m_s : float, optional
        Peak gust velocity (m/s TAS); by default the CS 25.341 design value.
    altitude_m, alleviation : float
        For the design amplitude: altitude (m) and ``F_g``.
    start_s : float
        Time the aircraft enters the gust (s).
    direction : GustDirection
        Up-gust (default) or down-gust.

    Returns
    -------
    TimeSignals
        One channel ``w`` (m/s) in body axes, positive down: an up-gust is negative.
    """
    H = as_scalar(gradient_m, "gradient_length", positive=True, unit="m")
    V = as_scalar(airspeed_m_s, "airspeed", positive=True, unit="m/s")
    T = as_scalar(duration_s, "duration", positive=True, unit="s")
    step = as_scalar(dt, "dt", positive=True, unit="s")
    t0 = as_scalar(start_s, "start", nonnegative=True, unit="s")
    if step > T:
        raise ValidationError(f"dt: expected at most the duration ({T} s), got {step} s")
    U = (
        design_amplitude(H, altitude_m, alleviation)
        if amplitude_m_s is None
        else as_scalar(amplitude_m_s, "amplitude", positive=True, unit="m/s")
    )
    n_samples = math.floor(T / step + 1e-9) + 1
    # time, the gust and their CSV-bound copies: a few float64 arrays of n_samples
    check_memory(
        4 * 8.0 * n_samples,
        f"dt: {n_samples} samples of {T:g} s",
        advice="a larger dt or a shorter duration",
    )
    time = step * np.arange(n_samples, dtype=float)
    s = V * (time - t0)
    inside = (s >= 0.0) & (s <= 2.0 * H)
    upward = np.where(inside, 0.5 * U * (1.0 - np.cos(np.pi * s / H)), 0.0)
    sign = -1.0 if GustDirection(direction) is GustDirection.UP else 1.0
    return TimeSignals(time=time, values=sign * upward, names=("w",), units=("m/s",))
