"""The records a predictor is fitted on or scored with: plain arrays or :class:`TimeSignals`.

:class:`~fusevib.core.signals.TimeSignals` carry their channel names, units and sample time,
so a predictor fitted on them stores the names and units, and refuses records sampled at
another rate (:func:`check_sample_time`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray, as_scalar, as_signal_array

#: Largest relative difference between two sample times that count as the same.
DT_RTOL = 1e-6


@dataclass(frozen=True)
class Records:
    """One or several records of the same channels.

    Attributes
    ----------
    values : list of ndarray, each shape (n_samples_k, n_channels)
        The samples, time first.
    names, units : tuple of str
        Channel names and units of :class:`TimeSignals` records; empty for plain arrays.
    dt : float or None
        Sample time (s) of :class:`TimeSignals` records; None for plain arrays.
    """

    values: list[FloatArray]
    names: tuple[str, ...]
    units: tuple[str, ...]
    dt: float | None


def check_sample_time(actual: float, expected: float, name: str) -> float:
    """``actual`` (s) when it equals ``expected`` to :data:`DT_RTOL`; an error naming ``name``."""
    step = as_scalar(actual, name, positive=True, unit="s")
    if abs(step - expected) > DT_RTOL * expected:
        raise ValidationError(
            f"{name}: sampled every {step:.6g} s, expected {expected:.6g} s; resample it first"
        )
    return step


def gather(value: Any, name: str, dt: float | None = None) -> Records:
    """One record or a list of them (one per load case), checked alike.

    Parameters
    ----------
    value : TimeSignals or array_like (n_samples, n_channels), or a list of them
        The records; all plain arrays or all :class:`TimeSignals`.
    name : str
        The argument's name, for messages.
    dt : float, optional
        The sample time (s) the :class:`TimeSignals` must have.

    Returns
    -------
    Records
    """
    many = isinstance(value, list | tuple) and bool(value)
    if many and not (isinstance(value[0], TimeSignals) or np.ndim(value[0]) == 2):
        many = False
    if isinstance(value, list | tuple) and not value:
        raise ValidationError(f"{name}: expected at least one record, got an empty sequence")
    items = list(value) if many else [value]
    signals = [item for item in items if isinstance(item, TimeSignals)]
    which = [f"{name}[{k}]" if many else name for k in range(len(items))]
    if not signals:
        return Records(
            [as_signal_array(item, label) for item, label in zip(items, which, strict=True)],
            (),
            (),
            None,
        )
    if len(signals) != len(items):
        raise ValidationError(f"{name}: expected all records as TimeSignals or all as arrays")
    first = signals[0]
    step = first.dt if dt is None else check_sample_time(first.dt, dt, which[0])
    for record, label in zip(signals[1:], which[1:], strict=True):
        check_sample_time(record.dt, step, label)
        if set(record.names) != set(first.names):
            raise ValidationError(
                f"{label}: expected the channels of {which[0]} ({', '.join(first.names)}), "
                f"got {', '.join(record.names)}"
            )
    return Records(
        [record.select(first.names).values for record in signals],
        first.names,
        first.units,
        step,
    )
