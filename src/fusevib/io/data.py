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
import struct
import warnings
import zlib
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.core.exceptions import FusevibError, ValidationError
from fusevib.core.memory import check_memory, memory_budget
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray
from fusevib.io.csv_reader import read_csv_columns
from fusevib.io.text import check_file_size, size_text

#: Largest relative deviation of one time step from the mean step for "uniform" data.
READ_UNIFORM_RTOL = 1e-3
TIME = "time"
#: Peak bytes of memory per byte of CSV, read in blocks (:mod:`fusevib.io.csv_reader`, which
#: adds one block's memory): 8-byte floats from as little as 2 bytes of text (``1,``: 4), and
#: the time column split from the values (4); 9 leaves a margin.
CSV_MEMORY_PER_BYTE = 9.0
#: Peak bytes per byte of (uncompressed) NetCDF or MATLAB data: the arrays read (1), their
#: float64 copies (1 for doubles, more for narrower types), the columns stacked and split (2).
BINARY_MEMORY_PER_BYTE = 8.0
#: What scipy's readers raise on a damaged file (random bytes, truncation, a bad header).
_READ_ERRORS: tuple[type[BaseException], ...] = (OSError, EOFError, ValueError, TypeError)
_READ_ERRORS += (IndexError, KeyError, AttributeError, OverflowError, MemoryError, Warning)
_READ_ERRORS += (NotImplementedError, UnboundLocalError, ZeroDivisionError, struct.error)
_READ_ERRORS += (zlib.error,)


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
        except _READ_ERRORS as exc:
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


def load_mat(source: Path, *, squeeze_me: bool) -> dict[str, Any]:
    """Read a MATLAB file with ``scipy.io.loadmat``; a damaged file is a ValidationError.

    The file's size, and for compressed v7 files the size of each variable unpacked, are
    checked against the memory budget first, and v5/v7 files are walked by
    :func:`_check_mat5` before scipy reads them.

    Parameters
    ----------
    source : Path
        The file.
    squeeze_me : bool
        Passed to ``loadmat``.

    Returns
    -------
    dict
        The variables, by name.
    """
    import scipy.io
    from scipy.io.matlab import MatReadError

    check_file_size(source, bytes_per_file_byte=BINARY_MEMORY_PER_BYTE, what="MATLAB data")
    try:
        _check_mat5(source)
        with warnings.catch_warnings():  # a variable scipy cannot read is an error here
            warnings.simplefilter("error")
            content: dict[str, Any] = scipy.io.loadmat(source, squeeze_me=squeeze_me)
    except ValidationError:
        raise
    except NotImplementedError:
        raise ValidationError(
            f"{source.name} is a MATLAB v7.3 (HDF5) file; fusevib reads .mat files up to v7. "
            "Save it with save(file, '-v7')"
        ) from None
    except (MatReadError, *_READ_ERRORS) as exc:  # type: ignore[misc]
        raise ValidationError(
            f"{source.name}: cannot read MATLAB file (damaged or not a .mat file): {exc}"
        ) from None
    return content


_MI_MATRIX, _MI_COMPRESSED = 14, 15
#: Data-type codes scipy's v5 reader has a type for. It looks the code of a numeric or text
#: element up in a table unchecked, and any other code crashes the interpreter (scipy 1.17,
#: scipy/scipy#25349), so such a file is refused before scipy reads it.
_MI_KNOWN = frozenset({1, 2, 3, 4, 5, 6, 7, 9, 12, 13, 16, 17, 18})
_MAX_DEPTH = 64


def _check_mat5(source: Path) -> None:
    """Follow scipy's reads through a MATLAB v5/v7 file; refuse what would crash scipy."""
    with source.open("rb") as handle:
        head = handle.read(128)
        # scipy's own test: v4 when the first bytes hold a zero, else v5/v7 from byte 124.
        if len(head) < 128 or 0 in head[:4] or head[124 + int(head[126] == ord("I"))] != 1:
            return  # not v5: scipy's pure-Python readers refuse it with an exception

        def read(pos: int, n: int) -> bytes:
            handle.seek(pos)
            return handle.read(n)

        walk = _MatWalk(read, source.stat().st_size, "<" if head[126:128] == b"IM" else ">")
        walk.source = source.name
        walk.variables(128)


def _slice(data: bytes, at: int, n: int) -> bytes:
    return data[at : at + n]


class _MatWalk:
    """The element tags of a v5 stream, read in the order scipy reads them (not by sizes)."""

    def __init__(self, read: Callable[[int, int], bytes], size: int, order: str) -> None:
        self.read, self.size, self.order = read, size, order
        self.source, self.pos, self.unpacked = "", 0, 0

    def damaged(self, what: str) -> ValidationError:
        return ValidationError(f"{self.source}: damaged MATLAB file: {what}")

    def tag(self, small: bool) -> tuple[int, int, int]:
        """Read the tag at ``pos``: type code, byte count, where the data start; skip it."""
        if self.pos + 8 > self.size:
            raise self.damaged(f"it ends inside an element at byte {self.pos}")
        word, count = struct.unpack(self.order + "II", self.read(self.pos, 8))
        if small and word >> 16:  # a small element: 2-byte count and type, 4 bytes of data
            mdtype, count, start, self.pos = word & 0xFFFF, word >> 16, self.pos + 4, self.pos + 8
        else:
            mdtype, start = word, self.pos + 8
            self.pos = start + (count + 7) // 8 * 8
        if start + count > self.size:
            raise self.damaged(f"an element of {count} bytes at byte {start - 8} passes the end")
        return mdtype, count, start

    def element(self) -> tuple[int, int, int]:
        mdtype, count, start = self.tag(small=True)
        if mdtype not in _MI_KNOWN:
            raise self.damaged(f"unknown data type {mdtype} at byte {start - 8}")
        return mdtype, count, start

    def integers(self) -> tuple[int, ...]:
        _, count, start = self.element()
        if count % 4:
            raise self.damaged(f"{count} bytes of 4-byte integers at byte {start}")
        return struct.unpack(f"{self.order}{count // 4}i", self.read(start, count // 4 * 4))

    def variables(self, pos: int) -> None:
        """Check each top-level variable, unpacking compressed ones within the memory budget."""
        while pos + 8 <= self.size:
            self.pos = pos
            mdtype, count, start = self.tag(small=False)
            pos = start + count  # scipy seeks here after each variable
            if mdtype == _MI_COMPRESSED:
                limit = int(memory_budget() / BINARY_MEMORY_PER_BYTE) + 1
                data = zlib.decompressobj().decompress(self.read(start, count), limit)
                self.unpacked += len(data)
                check_memory(
                    self.unpacked * BINARY_MEMORY_PER_BYTE,
                    f"{self.source}: {size_text(self.unpacked)} (or more) of MATLAB data",
                    advice="a smaller file",
                )
                inner = _MatWalk(partial(_slice, data), len(data), self.order)
                inner.source = self.source
                inner.matrix(0)
            elif mdtype == _MI_MATRIX:
                self.pos = start - 8
                self.matrix(0)

    def matrix(self, depth: int) -> None:
        """Check one miMATRIX element from its tag, as scipy's ``read_mi_matrix`` reads it."""
        mdtype, count, start = self.tag(small=False)
        self.pos = start
        if count == 0 or mdtype != _MI_MATRIX:
            return  # empty, or refused by scipy itself
        if depth > _MAX_DEPTH:
            raise self.damaged(f"variables nested more than {_MAX_DEPTH} deep")
        flags, dims = self.integers(), self.integers()
        self.element()  # the name
        kind = flags[0] & 0xFF
        if len(flags) != 2 or len(dims) < 2:  # scipy reads past a shorter list
            raise self.damaged(f"array flags {flags} and dimensions {dims} at byte {start}")
        if min(dims) < 0 or float(np.prod(dims, dtype=float)) > 2.0**48:
            raise self.damaged(f"impossible dimensions {dims}")
        n = int(np.prod(dims, dtype=float))
        parts = {4: 1, 5: 3, 6: 1, 7: 1, 8: 1, 9: 1, 10: 1, 11: 1, 12: 1, 13: 1, 14: 1, 15: 1}
        if kind in parts:  # text, sparse (indices and values), numbers; then imaginary parts
            for _ in range(parts[kind] + (kind != 4 and bool(flags[0] & 0x800))):
                self.element()
        elif kind in (1, 16):  # cells, function handles
            for _ in range(n if kind == 1 else 1):
                self.matrix(depth + 1)
        elif kind in (2, 3):  # structs and objects: field names, then the fields' values
            if kind == 3:
                self.element()  # the class name
            length = self.integers()
            _, names, _ = self.element()
            fields = names // length[0] if length and length[0] > 0 else 0
            for _ in range(n * fields):
                self.matrix(depth + 1)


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
