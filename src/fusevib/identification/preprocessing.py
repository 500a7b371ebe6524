"""Preparing measured signals for identification: trend removal and resampling.

Thin wrappers over ``scipy.signal`` that keep channel names, units and the time vector right.
"""

from __future__ import annotations

import enum
from fractions import Fraction

import numpy as np
import scipy.signal

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals


class Trend(enum.Enum):
    """What :func:`detrend` removes from each channel."""

    CONSTANT = "constant"  # the mean
    LINEAR = "linear"  # the least-squares straight line


def detrend(signals: TimeSignals, kind: Trend = Trend.CONSTANT) -> TimeSignals:
    """Remove each channel's mean or straight-line trend (``scipy.signal.detrend``)."""
    kind = Trend(kind)
    values = scipy.signal.detrend(signals.values, axis=0, type=kind.value)
    return TimeSignals(signals.time, values, signals.names, signals.units)


def resample(signals: TimeSignals, dt: float) -> TimeSignals:
    """Resample uniformly sampled signals to sample time ``dt`` (s).

    Polyphase filtering (``scipy.signal.resample_poly``, Kaiser-windowed anti-aliasing FIR) by
    the rational ratio closest to ``signals.dt / dt`` with a denominator up to 1000. Content
    above the new Nyquist frequency is removed, not folded.
    """
    if dt <= 0 or not np.isfinite(dt):
        raise ValidationError(f"dt: expected a positive sample time in s, got {dt}")
    ratio = Fraction(signals.dt / dt).limit_denominator(1000)
    if ratio.numerator == 0:
        raise ValidationError(f"dt: {dt} s is too long for a record of {signals.time[-1]} s")
    values = scipy.signal.resample_poly(signals.values, ratio.numerator, ratio.denominator, axis=0)
    new_dt = signals.dt * ratio.denominator / ratio.numerator
    time = signals.time[0] + new_dt * np.arange(values.shape[0])
    return TimeSignals(time, values, signals.names, signals.units)
