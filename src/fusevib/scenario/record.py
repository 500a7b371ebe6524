"""``FlightRecord``: what one flight recorded, and its xarray / NetCDF form.

A record holds, on one time vector: the recorded sensor voltages, the fuselage's six DOFs, the
nodal loads, the patches' open-circuit voltages and the gust velocities (when the loads came
from a gust). :meth:`FlightRecord.to_dataset` gives an :class:`xarray.Dataset` with one 1-D
variable per channel along ``time``, each with its ``units`` and its ``group`` (``sensors``,
``fuselage``, ``loads``, ``open_circuit``, ``disturbance``) as attributes, and the flight's
settings as dataset attributes. :meth:`FlightRecord.write` stores it as NetCDF-3 (xarray's
``scipy`` engine, no HDF5 library needed), which ``fusevib identify`` and
``fusevib predictor fit`` read as they are, and :func:`read_flight` reads it back.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray

if TYPE_CHECKING:
    import xarray

#: The groups of channels in a record, in the order they are stored.
GROUPS = ("sensors", "fuselage", "loads", "open_circuit", "disturbance")
#: ``schema`` attribute of a stored record.
SCHEMA = "fusevib.flight/1"


@dataclass(frozen=True, eq=False)
class FlightRecord:
    """The signals of one flight, sampled together.

    Attributes
    ----------
    sensors : TimeSignals
        Recorded patch voltages ``V_R<i>``, ``V_L<i>`` (V), after the measurement chain.
    fuselage : TimeSignals
        The fuselage's ``x, y, z`` (m) and ``rx, ry, rz`` (rad).
    loads : TimeSignals
        Nodal lift ``F_R<k>``, ``F_L<k>`` (N, positive up).
    open_circuit : TimeSignals
        The patches' open-circuit voltages ``Voc_R<i>``, ``Voc_L<i>`` (V), before the chain.
    disturbance : TimeSignals or None
        Gust velocities at the reference point (m/s, rad/s); None when forces were given.
    attributes : dict
        The flight's settings (airspeed, altitude, seeds, disturbance), numbers and strings.
    """

    sensors: TimeSignals
    fuselage: TimeSignals
    loads: TimeSignals
    open_circuit: TimeSignals
    disturbance: TimeSignals | None = None
    attributes: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        """Check that every group present is a :class:`TimeSignals` on the time of ``sensors``."""
        for name in GROUPS:
            signals = getattr(self, name)
            if signals is None:
                continue
            if not isinstance(signals, TimeSignals):
                raise ValidationError(f"{name}: expected TimeSignals, got {type(signals).__name__}")
            if signals.n_samples != self.sensors.n_samples or not np.array_equal(
                signals.time, self.sensors.time
            ):
                raise ValidationError(f"{name}: expected the time vector of sensors")

    @property
    def time(self) -> FloatArray:
        """Sample times (s), shape (n_samples,)."""
        return self.sensors.time

    @property
    def dt(self) -> float:
        """Sample time (s)."""
        return self.sensors.dt

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return self.sensors.n_samples

    def groups(self) -> dict[str, TimeSignals]:
        """Return the groups of channels that are present, by name (see :data:`GROUPS`)."""
        return {name: getattr(self, name) for name in GROUPS if getattr(self, name) is not None}

    def to_dataset(self) -> xarray.Dataset:
        """Convert the record to an :class:`xarray.Dataset` (see the module docstring).

        Returns
        -------
        xarray.Dataset
        """
        import xarray

        variables: dict[str, Any] = {}
        for group, signals in self.groups().items():
            for k, name in enumerate(signals.names):
                if name in variables:
                    raise ValidationError(f"{group}: channel {name!r} is also in another group")
                variables[name] = xarray.Variable(
                    ("time",),
                    signals.values[:, k],
                    {"units": signals.units[k], "group": group},
                )
        attrs = {"schema": SCHEMA, **_plain_attributes(self.attributes)}
        return xarray.Dataset(
            variables, coords={"time": ("time", self.time, {"units": "s"})}, attrs=attrs
        )

    @classmethod
    def from_dataset(cls, dataset: xarray.Dataset, *, source: str = "dataset") -> FlightRecord:
        """Rebuild a record from :meth:`to_dataset`'s form.

        Parameters
        ----------
        dataset : xarray.Dataset
            With a ``time`` coordinate and variables carrying a ``group`` attribute.
        source : str, default "dataset"
            How it is named in error messages (a file name).

        Returns
        -------
        FlightRecord
        """
        if "time" not in dataset.coords:
            raise ValidationError(f"{source}: expected a 'time' coordinate (s)")
        time = np.asarray(dataset["time"].values, dtype=float)
        members: dict[str, list[str]] = {group: [] for group in GROUPS}
        for name, variable in dataset.data_vars.items():
            group = variable.attrs.get("group")
            if group in members:
                members[group].append(str(name))
        for group in ("sensors", "fuselage", "loads", "open_circuit"):
            if not members[group]:
                raise ValidationError(
                    f"{source}: no variable has group = {group!r}; expected a flight record "
                    f"written by FlightRecord.write ({SCHEMA})"
                )

        def signals(group: str) -> TimeSignals | None:
            names = members[group]
            if not names:
                return None
            values = np.column_stack([np.asarray(dataset[n].values, dtype=float) for n in names])
            units = tuple(str(dataset[n].attrs.get("units", "")) for n in names)
            return TimeSignals(time, values, tuple(names), units)

        attributes = {k: v for k, v in dataset.attrs.items() if k != "schema"}
        sensors, fuselage, loads, open_circuit = (
            signals(g) for g in ("sensors", "fuselage", "loads", "open_circuit")
        )
        assert sensors is not None
        assert fuselage is not None
        assert loads is not None
        assert open_circuit is not None
        return cls(sensors, fuselage, loads, open_circuit, signals("disturbance"), attributes)

    def write(self, path: str | os.PathLike[str]) -> None:
        """Write the record as NetCDF-3 (``.nc``), atomically.

        Parameters
        ----------
        path : path-like
            The file to write; it must end in ``.nc``.
        """
        from fusevib.io.atomic import atomic_write_bytes

        target = Path(path)
        if target.suffix.lower() != ".nc":
            raise ValidationError(f"path: expected a .nc file name, got {target.name!r}")
        data = self.to_dataset().to_netcdf(None, engine="scipy", format="NETCDF3_64BIT")
        atomic_write_bytes(target, bytes(data))


def read_flight(path: str | os.PathLike[str]) -> FlightRecord:
    """Read a record written by :meth:`FlightRecord.write`.

    Parameters
    ----------
    path : path-like
        A ``.nc`` file.

    Returns
    -------
    FlightRecord
    """
    import xarray

    source = Path(path)
    if not source.is_file():
        raise ValidationError(f"flight record {str(source)!r} does not exist")
    try:
        with xarray.open_dataset(source, engine="scipy") as dataset:
            dataset.load()
            return FlightRecord.from_dataset(dataset, source=source.name)
    except (OSError, ValueError, TypeError) as exc:
        if isinstance(exc, ValidationError):
            raise
        raise ValidationError(f"{source.name}: cannot read as NetCDF-3: {exc}") from None


def _plain_attributes(attributes: dict[str, Any]) -> dict[str, Any]:
    """Attributes NetCDF-3 can hold: 32-bit integers, floats and strings (others as text)."""
    plain: dict[str, Any] = {}
    for key, value in attributes.items():
        if isinstance(value, bool):
            plain[key] = int(value)
        elif isinstance(value, int) and not -(2**31) <= value < 2**31:
            plain[key] = str(value)
        elif isinstance(value, int | float | str):
            plain[key] = value
        else:
            plain[key] = str(value)
    return plain
