"""Reading sampled signals from CSV, NetCDF (3 and 4) and MATLAB ``.mat`` files.

Every format gives a :class:`~fusevib.core.signals.TimeSignals` with named channels:

- **CSV** (UTF-8, a byte-order mark allowed): a header row of unique column names, then one
  row of numbers per sample. A ``time`` column (s) is required when ``require_time`` is set
  (identification data). Blank lines and ``#`` comments are skipped; messages give file line
  numbers (the header is line 1).
- **NetCDF** (``.nc``): NetCDF-3 (classic or 64-bit offset) read with ``scipy.io``, NetCDF-4
  (HDF5) read with xarray's ``h5netcdf`` engine (chosen by the file's first bytes). A ``time``
  variable and one 1-D variable per channel along the time dimension; a ``units`` attribute
  becomes the channel's unit.
- **MATLAB** (``.mat`` up to v7, read with ``scipy.io``): a ``time`` vector and one vector per
  channel, all with the same number of samples. Scalars, text and structs are ignored; any
  other numeric variable is an error (a matrix is not read as several channels).

Uniform sampling (``require_uniform``) allows steps that differ by at most 0.1 % of the mean
step, the precision of time columns printed with a few digits; the time vector is then
regenerated as ``t0 + k dt`` so that downstream code sees one exact ``dt``.

Every reader checks the file's size against the memory budget before reading it
(:func:`~fusevib.io.text.check_file_size`), and a damaged file gives a
:class:`~fusevib.core.exceptions.ValidationError` naming it.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.core.exceptions import FusevibError, ValidationError
from fusevib.core.memory import check_memory
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray
from fusevib.io.csv_reader import read_csv_columns
from fusevib.io.mat_file import load_mat
from fusevib.io.text import BINARY_MEMORY_PER_BYTE, READ_ERRORS, check_file_size, size_text

#: Largest relative deviation of one time step from the mean step for "uniform" data.
READ_UNIFORM_RTOL = 1e-3
TIME = "time"
#: Peak bytes of memory per byte of CSV, read in blocks (:mod:`fusevib.io.csv_reader`, which
#: adds one block's memory): 8-byte floats from as little as 2 bytes of text (``1,``: 4), and
#: the time column split from the values (4); 9 leaves a margin.
CSV_MEMORY_PER_BYTE = 9.0


def read_signals(
    path: str | os.PathLike[str],
    *,
    require_time: bool = True,
    require_uniform: bool = True,
) -> TimeSignals:
    """Read signals from a CSV, NetCDF-3/NetCDF-4 or ``.mat`` file (by extension).

    Parameters
    ----------
    path : path-like
        File to read; error messages name it (``data.csv: ...``).
    require_time : bool
        The file must have a ``time`` column (s). Without one, time is the sample index.
    require_uniform : bool
        The time steps must be uniform (see the module docstring).

    Returns
    -------
    TimeSignals
        Time (s), shape (n_samples,), and the other columns, shape (n_samples, n_channels).
    """
    source = Path(path)
    if not source.is_file():
        raise ValidationError(f"file {str(source)!r} does not exist")
    suffix = source.suffix.lower()
    if suffix == ".csv":
        columns, names, units, where = _read_csv(source)
    elif suffix in (".nc", ".cdf", ".netcdf"):
        columns, names, units = _read_netcdf(source)
        where = _sample
    elif suffix == ".mat":
        columns, names, units = _read_mat(source)
        where = _sample
    else:
        raise ValidationError(f"expected a .csv, .nc or .mat file, got {source.name!r}")
    return _assemble(columns, names, units, source, where, require_time, require_uniform)


def _sample(row: int) -> str:
    return f"sample {row + 1}"


def _read_csv(
    source: Path,
) -> tuple[FloatArray, list[str], list[str], Callable[[int], str]]:
    columns, names, where = read_csv_columns(source, bytes_per_file_byte=CSV_MEMORY_PER_BYTE)
    return columns, names, [""] * len(names), where


def _read_netcdf(source: Path) -> tuple[FloatArray, list[str], list[str]]:
    import scipy.io

    check_file_size(source, bytes_per_file_byte=BINARY_MEMORY_PER_BYTE, what="NetCDF")
    with source.open("rb") as handle:
        magic = handle.read(4)
    found: dict[str, tuple[tuple[str, ...], Any, object]]
    if magic.startswith(b"\x89HDF"):
        found = _read_netcdf4_variables(source)
    elif not magic.startswith(b"CDF"):
        raise ValidationError(f"{source.name} is not a NetCDF file")
    else:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                with scipy.io.netcdf_file(source, "r", mmap=False) as nc:
                    found = {
                        key: (
                            tuple(var.dimensions),
                            np.asarray(var.data),
                            getattr(var, "units", b""),
                        )
                        for key, var in nc.variables.items()
                    }
        except READ_ERRORS as exc:
            raise ValidationError(f"{source.name}: cannot read NetCDF: {exc}") from None
    numeric = {k: v for k, v in found.items() if v[1].dtype.kind in "iuf"}
    if TIME in numeric:
        dims, data, _ = numeric[TIME]
        if data.ndim != 1:
            raise ValidationError(
                f"{source.name}: variable 'time' has shape {data.shape}; "
                "expected a vector of sample times (s)"
            )
        time_dim = dims[0]
    else:  # the dimension of the longest 1-D variable
        vectors = [(v[1].size, v[0][0]) for v in numeric.values() if v[1].ndim == 1]
        time_dim = max(vectors)[1] if vectors else ""
    variables = {}
    for key, (dims, data, units) in numeric.items():
        if time_dim not in dims:
            continue  # a coordinate or a constant, not a channel
        if dims != (time_dim,):
            raise ValidationError(
                f"{source.name}: variable {key!r} has dimensions ({', '.join(dims)}), shape "
                f"{data.shape}; expected one 1-D variable per channel along {time_dim!r}"
            )
        variables[key] = (np.array(data, dtype=float), _decode(units))
    return _columns_from_variables(variables, source)


def check_hdf5_opens(source: Path) -> None:
    """Open an HDF5 file with h5py and close it; refuse one h5py cannot open.

    h5netcdf 1.9 fails a second time, in its finalizer (an ``AttributeError`` printed as
    "Exception ignored"), on a file h5py cannot open or whose root attributes it cannot read,
    so such a file is refused here before h5netcdf sees it.

    Parameters
    ----------
    source : Path
        The file.

    Raises
    ------
    ValidationError
        Naming the file, with h5py's reason.
    """
    import h5py  # type: ignore[import-untyped]

    try:
        with h5py.File(source, "r") as handle:
            handle.attrs.get("_nc3_strict")  # what h5netcdf reads before it can close again
    except Exception as exc:  # OSError for damaged files; anything else is damage too
        raise ValidationError(f"{source.name}: cannot read NetCDF-4 (HDF5): {exc}") from None


def _read_netcdf4_variables(source: Path) -> dict[str, tuple[tuple[str, ...], Any, object]]:
    """Variables of a NetCDF-4 (HDF5) file through xarray's h5netcdf engine, as scipy's reader.

    Times are not decoded; a ``_FillValue`` becomes NaN (and then an error naming the sample)
    and ``scale_factor``/``add_offset`` are applied. The unpacked size of every variable is
    checked against the memory budget before any is read (HDF5 data may be compressed).
    """
    import xarray as xr

    check_hdf5_opens(source)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with xr.open_dataset(
                source, engine="h5netcdf", decode_times=False, decode_timedelta=False
            ) as ds:
                unpacked = sum(int(v.size) * v.dtype.itemsize for v in ds.variables.values())
                check_memory(
                    unpacked * BINARY_MEMORY_PER_BYTE,
                    f"{source.name}: {size_text(unpacked)} of NetCDF-4 data (unpacked)",
                    advice="a smaller file",
                )
                return {
                    str(key): (
                        tuple(str(d) for d in var.dims),
                        np.asarray(var.values),
                        var.attrs.get("units", ""),
                    )
                    for key, var in ds.variables.items()
                }
    except FusevibError:
        raise
    except Exception as exc:  # h5py and h5netcdf raise many kinds on a damaged file
        raise ValidationError(f"{source.name}: cannot read NetCDF-4 (HDF5): {exc}") from None


def _read_mat(source: Path) -> tuple[FloatArray, list[str], list[str]]:
    content = load_mat(source, squeeze_me=False)
    arrays = {
        key: value
        for key, value in content.items()
        if not key.startswith("__")
        and isinstance(value, np.ndarray)
        and value.dtype.kind in "iufc"
        and value.size > 1  # scalars (a sampling rate, a gain) are not channels
    }
    time = arrays.get(TIME)
    if time is not None and max(time.shape) != time.size:
        raise ValidationError(
            f"{source.name}: variable 'time' has shape {time.shape}; "
            "expected a vector of sample times (s)"
        )
    lengths = [v.size for v in arrays.values() if max(v.shape) == v.size]
    n = time.size if time is not None else max(lengths, default=0)
    for key, value in arrays.items():
        if max(value.shape) != value.size or value.size != n:
            raise ValidationError(
                f"{source.name}: variable {key!r} has shape {value.shape}; expected a vector "
                f"of {n} samples (one variable per channel)"
            )
        if value.dtype.kind == "c":
            raise ValidationError(f"{source.name}: variable {key!r} is complex; expected real")
    variables = {key: (np.asarray(v, dtype=float).reshape(-1), "") for key, v in arrays.items()}
    return _columns_from_variables(variables, source)


def _decode(value: object) -> str:
    return value.decode(errors="replace") if isinstance(value, bytes) else str(value)


#: Rows stacked at a time by :func:`_columns_from_variables`.
STACK_ROWS = 16384


def _columns_from_variables(
    variables: dict[str, tuple[FloatArray, str]], source: Path
) -> tuple[FloatArray, list[str], list[str]]:
    """Stack vectors of one length (the readers check it), ``time`` first."""
    if not variables:
        raise ValidationError(f"{source.name}: no vectors of samples found")
    names = [TIME] if TIME in variables else []
    names += [key for key in variables if key != TIME]
    vectors = [variables[key][0] for key in names]
    columns = np.empty((vectors[0].size, len(names)))
    # A block of rows at a time, transposed in cache: 4x faster than numpy.column_stack's
    # strided writes at 10^6 x 67 (0.65 s against 2.5 s).
    for start in range(0, columns.shape[0], STACK_ROWS):
        rows = slice(start, start + STACK_ROWS)
        columns[rows] = np.array([v[rows] for v in vectors]).T
    return columns, names, [variables[key][1] for key in names]


def _assemble(
    columns: FloatArray,
    names: list[str],
    units: list[str],
    source: Path,
    where: Callable[[int], str],
    require_time: bool,
    require_uniform: bool,
) -> TimeSignals:
    """Check the columns and split off time; ``where(row)`` names a data row for messages."""
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValidationError(f"{source.name}: repeated column names: {', '.join(duplicates)}")
    bad = ~np.isfinite(columns)
    if bad.any():
        row, col = (int(v) for v in np.argwhere(bad)[0])
        raise ValidationError(
            f"{source.name}: {where(row)}, column {names[col]!r} has a NaN or infinite value "
            f"({columns[row, col]}); expected a finite number"
        )
    if TIME in names:
        t_col = names.index(TIME)
        time = columns[:, t_col]
        values = np.delete(columns, t_col, axis=1)
        units = units[:t_col] + units[t_col + 1 :]
        names = names[:t_col] + names[t_col + 1 :]
    elif require_time:
        raise ValidationError(f"{source.name}: expected a 'time' column (s)")
    else:
        time = np.arange(columns.shape[0], dtype=float)
        values = columns
    steps = np.diff(time)
    if steps.size and np.any(steps <= 0.0):
        row = int(np.flatnonzero(steps <= 0.0)[0]) + 1
        raise ValidationError(
            f"{source.name}: {where(row)}: time must increase, but {time[row]} s follows "
            f"{time[row - 1]} s ({where(row - 1)})"
        )
    if require_uniform:
        if time.size < 2:
            raise ValidationError(f"{source.name}: expected at least 2 samples")
        dt = (time[-1] - time[0]) / (time.size - 1)
        worst = int(np.argmax(np.abs(steps - dt)))
        if abs(steps[worst] - dt) > READ_UNIFORM_RTOL * dt:
            raise ValidationError(
                f"{source.name}: time steps are not uniform: the step from {where(worst)} to "
                f"{where(worst + 1)} is {steps[worst]:.6g} s, the mean step is {dt:.6g} s"
            )
        time = time[0] + dt * np.arange(time.size)
    values.setflags(write=False)  # this reader's own array: TimeSignals keeps it, no copy
    return TimeSignals(time=time, values=values, names=tuple(names), units=tuple(units))
