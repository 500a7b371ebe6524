"""Sampled time signals: a time vector and time-first values ``(n_samples, n_channels)``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import (
    FloatArray,
    as_labels,
    as_signal_array,
    as_vector,
    default_labels,
    index_of,
)

#: Relative tolerance on the sample spacing for a time vector to count as uniform.
UNIFORM_RTOL = 1e-6


@dataclass(frozen=True, eq=False)
class TimeSignals:
    """Sampled signals sharing one time vector.

    Parameters
    ----------
    time : array_like, shape (n_samples,)
        Sample times (s), strictly increasing.
    values : array_like, shape (n_samples, n_channels)
        Samples, time first. A 1-D array is one channel.
    names : sequence of str, optional
        One unique name per channel. Default ``ch1 ... chN``.
    units : sequence of str, optional
        SI unit of each channel (``"m"``, ``"rad"``, ``"N"``, ``"V"``, ...). Empty when unknown.
    """

    time: FloatArray
    values: FloatArray
    names: tuple[str, ...] = ()
    units: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Check ``time`` (increasing, one per row of ``values``); store the arrays, default names and units."""
        time = as_vector(self.time, "time")
        # A read-only float64 array (as the file readers hand over) is kept without a copy.
        given = self.values
        private = isinstance(given, np.ndarray) and given.dtype == np.float64
        values = as_signal_array(given, "values", copy=not (private and not given.flags.writeable))
        if values.shape[0] != time.shape[0]:
            raise ValidationError(
                f"values: expected {time.shape[0]} samples (rows) to match time, "
                f"got shape {values.shape}"
            )
        if time.shape[0] >= 2 and np.any(np.diff(time) <= 0.0):
            first = int(np.flatnonzero(np.diff(time) <= 0.0)[0])
            raise ValidationError(
                f"time: expected strictly increasing samples, got time[{first + 1}] = "
                f"{time[first + 1]} after time[{first}] = {time[first]}"
            )
        n = values.shape[1]
        names = as_labels(self.names, "names", length=n) if self.names else default_labels("ch", n)
        units = tuple(self.units) if self.units else ("",) * n
        if len(units) != n:
            raise ValidationError(f"units: expected {n} units, got {len(units)}")
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "units", units)

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.values.shape[0])

    @property
    def n_channels(self) -> int:
        """Number of channels."""
        return int(self.values.shape[1])

    @property
    def is_uniform(self) -> bool:
        """True when the sample spacing is constant (within ``UNIFORM_RTOL``)."""
        if self.n_samples < 2:
            return False
        steps = np.diff(self.time)
        return bool(np.max(np.abs(steps - steps.mean())) <= UNIFORM_RTOL * steps.mean())

    @property
    def dt(self) -> float:
        """Sample time (s) of uniformly sampled signals; raises otherwise."""
        if not self.is_uniform:
            raise ValidationError("time: expected uniformly spaced samples to define dt")
        return float((self.time[-1] - self.time[0]) / (self.n_samples - 1))

    def channel(self, name: str) -> FloatArray:
        """Return the samples of the channel called ``name``, shape (n_samples,)."""
        return self.values[:, index_of(self.names, name, "channel")]

    def select(self, names: Sequence[str]) -> TimeSignals:
        """Return a new :class:`TimeSignals` with the named channels, in that order."""
        idx = [index_of(self.names, name, "channel") for name in names]
        return TimeSignals(
            time=self.time,
            values=self.values[:, idx],
            names=tuple(self.names[i] for i in idx),
            units=tuple(self.units[i] for i in idx),
        )
