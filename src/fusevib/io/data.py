"""Reading sampled signals from CSV, NetCDF-3 and MATLAB ``.mat`` files.

Every format gives a :class:`~fusevib.core.signals.TimeSignals` with named channels:

- **CSV**: a header row of unique column names, then one row of numbers per sample. A ``time``
  column (s) is required when ``require_time`` is set (identification data).
- **NetCDF** (``.nc``, NetCDF-3 classic or 64-bit offset, read with ``scipy.io``): a ``time``
  variable and one 1-D variable per channel along the time dimension; a ``units`` attribute
  becomes the channel's unit. NetCDF-4 (HDF5) files are rejected with a message saying so.
- **MATLAB** (``.mat`` up to v7, read with ``scipy.io``): a ``time`` vector and one vector per
  channel, all with the same number of samples.

Uniform sampling (``require_uniform``) allows steps that differ by at most 0.1 % of the mean
step, the precision of time columns printed with a few digits; the time vector is then
regenerated as ``t0 + k dt`` so that downstream code sees one exact ``dt``.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray

#: Largest relative deviation of one time step from the mean step for "uniform" data.
READ_UNIFORM_RTOL = 1e-3
TIME = "time"


def read_signals(
    path: str | os.PathLike[str],
    *,
    require_time: bool = True,
    require_uniform: bool = True,
) -> TimeSignals:
    """Read signals from a CSV, NetCDF-3 or ``.mat`` file (by extension).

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
        columns, names, units = _read_csv(source)
    elif suffix in (".nc", ".cdf", ".netcdf"):
        columns, names, units = _read_netcdf(source)
    elif suffix == ".mat":
        columns, names, units = _read_mat(source)
    else:
        raise ValidationError(f"expected a .csv, .nc or .mat file, got {source.name!r}")
    return _assemble(columns, names, units, source, require_time, require_uniform)


def _parse_fast(body: str, n_columns: int) -> FloatArray | None:
    """Numbers of a well-formed CSV body in one C pass, or ``None`` to let loadtxt explain.

    ``numpy.fromstring`` reads about twice as fast as ``loadtxt``; any irregularity (a token
    that is not a number, a ragged row, blank lines, CRLF) falls back to ``loadtxt``, which
    also gives the precise error.
    """
    text = body.rstrip("\n")
    if not text or "\r" in text or "\n\n" in text:
        return None
    n_rows = text.count("\n") + 1
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", DeprecationWarning)
            flat = np.fromstring(text.replace("\n", ","), dtype=float, sep=",")
    except (DeprecationWarning, ValueError):
        return None
    if flat.size != n_rows * n_columns:
        return None
    values: FloatArray = flat.reshape(n_rows, n_columns)
    return values


def _read_csv(source: Path) -> tuple[FloatArray, list[str], list[str]]:
    with source.open(encoding="utf-8") as handle:
        header_line = handle.readline()
        body = handle.read()
    names = [field.strip().strip('"') for field in header_line.strip().split(",")]
    if not header_line.strip() or any(not n for n in names):
        raise ValidationError(f"{source.name}: expected a header row of column names")
    try:
        float(names[0])
    except ValueError:
        pass
    else:
        raise ValidationError(
            f"{source.name}: the first row holds numbers; expected a header row of names"
        )
    fast = _parse_fast(body, len(names))
    if fast is not None:
        return fast, names, [""] * len(names)
    try:
        with warnings.catch_warnings():  # "input contained no data" is reported below
            warnings.simplefilter("ignore", UserWarning)
            values = np.loadtxt(source, delimiter=",", skiprows=1, ndmin=2, dtype=float)
    except ValueError as exc:
        raise ValidationError(f"{source.name}: {exc}") from None
    if values.shape[0] == 0:
        raise ValidationError(f"{source.name}: no data rows after the header")
    if values.shape[1] != len(names):
        raise ValidationError(
            f"{source.name}: expected {len(names)} columns like the header, got {values.shape[1]}"
        )
    return values, names, [""] * len(names)


def _read_netcdf(source: Path) -> tuple[FloatArray, list[str], list[str]]:
    import scipy.io

    with source.open("rb") as handle:
        magic = handle.read(4)
    if magic.startswith(b"\x89HDF"):
        raise ValidationError(
            f"{source.name} is NetCDF-4 (HDF5); fusevib reads NetCDF-3 files. Save it "
            "with format='NETCDF3_64BIT' (xarray: ds.to_netcdf(path, format='NETCDF3_64BIT'))"
        )
    if not magic.startswith(b"CDF"):
        raise ValidationError(f"{source.name} is not a NetCDF file")
    try:
        with scipy.io.netcdf_file(source, "r", mmap=False) as nc:
            variables = {
                key: (np.array(var.data, dtype=float), _decode(getattr(var, "units", b"")))
                for key, var in nc.variables.items()
                if var.data.ndim == 1 and np.issubdtype(var.data.dtype, np.number)
            }
    except (OSError, ValueError, TypeError) as exc:
        raise ValidationError(f"{source.name}: cannot read NetCDF: {exc}") from None
    return _columns_from_variables(variables, source)


def _read_mat(source: Path) -> tuple[FloatArray, list[str], list[str]]:
    import scipy.io

    try:
        content = scipy.io.loadmat(source, squeeze_me=True)
    except (OSError, ValueError, NotImplementedError) as exc:
        raise ValidationError(f"{source.name}: cannot read MATLAB file: {exc}") from None
    variables = {
        key: (np.asarray(value, dtype=float).reshape(-1), "")
        for key, value in content.items()
        if not key.startswith("__")
        and isinstance(value, np.ndarray)
        and np.issubdtype(value.dtype, np.number)
        and value.ndim == 1
    }
    return _columns_from_variables(variables, source)


def _decode(value: object) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def _columns_from_variables(
    variables: dict[str, tuple[FloatArray, str]], source: Path
) -> tuple[FloatArray, list[str], list[str]]:
    if not variables:
        raise ValidationError(f"{source.name}: no 1-D numeric variables found")
    length = len(variables[TIME][0]) if TIME in variables else None
    names = [TIME] if TIME in variables else []
    names += [key for key in variables if key != TIME]
    lengths = {key: len(variables[key][0]) for key in names}
    length = length if length is not None else max(lengths.values())
    names = [key for key in names if lengths[key] == length]
    columns = np.column_stack([variables[key][0] for key in names])
    return columns, names, [variables[key][1] for key in names]


def _assemble(
    columns: FloatArray,
    names: list[str],
    units: list[str],
    source: Path,
    require_time: bool,
    require_uniform: bool,
) -> TimeSignals:
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValidationError(f"{source.name}: repeated column names: {', '.join(duplicates)}")
    bad = ~np.isfinite(columns)
    if bad.any():
        row, col = (int(v) for v in np.argwhere(bad)[0])
        raise ValidationError(
            f"{source.name}: column {names[col]!r} has a NaN or infinite value "
            f"at data row {row + 1}"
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
            f"{source.name}: time must increase, but time[{row}] = {time[row]} "
            f"follows time[{row - 1}] = {time[row - 1]}"
        )
    if require_uniform:
        if time.size < 2:
            raise ValidationError(f"{source.name}: expected at least 2 samples")
        dt = (time[-1] - time[0]) / (time.size - 1)
        worst = int(np.argmax(np.abs(steps - dt)))
        if abs(steps[worst] - dt) > READ_UNIFORM_RTOL * dt:
            raise ValidationError(
                f"{source.name}: time steps are not uniform: step {worst + 1} is "
                f"{steps[worst]:.6g} s, the mean step is {dt:.6g} s"
            )
        time = time[0] + dt * np.arange(time.size)
    return TimeSignals(time=time, values=values, names=tuple(names), units=tuple(units))
