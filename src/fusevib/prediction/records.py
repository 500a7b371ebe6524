"""The records a predictor is fitted on or scored with: plain arrays or :class:`TimeSignals`.

:class:`~fusevib.core.signals.TimeSignals` carry their channel names, units and sample time,
so a predictor fitted on them stores the names and units, and refuses records sampled at
another rate (:func:`check_sample_time`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.fuselage import FUSELAGE_DOFS, FUSELAGE_UNITS
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray, as_scalar, as_signal_array, default_labels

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


def by_name(signals: TimeSignals, names: tuple[str, ...], prefix: str, argument: str) -> FloatArray:
    """Take the channels ``names`` of ``signals``, in that order.

    A model fitted on plain arrays has the default names (``u1 ..``, ``y1 ..``): then the
    channels are taken by position, and their number must match.
    """
    if names == default_labels(prefix, len(names)):
        return as_signal_array(signals.values, argument, n_channels=len(names))
    missing = [name for name in names if name not in signals.names]
    if missing:
        raise ValidationError(
            f"{argument}: expected the model's channels {', '.join(names)}; missing "
            f"{', '.join(missing)} (its channels are {', '.join(signals.names)})"
        )
    return signals.select(names).values


def common_dt(u: Records, y: Records, dt: float | None) -> float:
    """Return the one sample time of every record (``dt``, or the records' own)."""
    if u.dt is not None and y.dt is not None:
        check_sample_time(y.dt, u.dt, "fuselage")
    found = u.dt if u.dt is not None else y.dt
    if found is None:
        if dt is None:
            raise ValidationError(
                "dt: expected the sample time (s) for plain-array records; or pass TimeSignals"
            )
        return check_sample_time(dt, dt, "dt")
    return found


def output_labels(
    y: Records, output_names: Sequence[str], output_units: Sequence[str]
) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Return the output names and units: given, the records', or the fuselage DOFs for six."""
    names = tuple(output_names) or y.names
    units = tuple(output_units) or y.units
    n_out = y.values[0].shape[1]
    if not names and n_out == len(FUSELAGE_DOFS):
        names = FUSELAGE_DOFS
    if not units and names == FUSELAGE_DOFS:
        units = FUSELAGE_UNITS
    return names, units
