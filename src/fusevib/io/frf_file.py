"""FRF files: universal files (data set 58) and NetCDF, read into a FrequencyResponse.

**NetCDF layout** (written by :func:`write_frf_netcdf`, read by :func:`read_frf`; NetCDF-3 and
NetCDF-4/HDF5 files alike, through xarray):

- dimensions ``frequency`` (n_f), ``output`` (n_outputs) and ``input`` (n_inputs);
- coordinate ``frequency`` (float, ``units = "Hz"``), ascending;
- coordinates ``output`` and ``input`` (strings): the channel names, e.g. DOF labels ``"12+z"``;
- variables ``output_units`` (along ``output``) and ``input_units`` (along ``input``), strings
  (``""`` when unknown);
- variables ``H_real`` and ``H_imag``, dimensions ``(frequency, output, input)``: the real and
  imaginary parts of the FRF, in ``output_units / input_units``. Real and imaginary parts are
  stored separately because NetCDF-3 and most NetCDF tools have no complex type;
- optional variable ``coherence``, dimensions ``(frequency, output)`` or ``(frequency, output,
  input)``, and global attributes ``estimator`` and ``n_averages`` (from
  :func:`~fusevib.gvt.frf_estimate.estimate_frf`); :func:`read_frf` ignores them.

Any other file, or a NetCDF file without this layout, gives a
:class:`~fusevib.core.exceptions.ValidationError` naming the file and what is missing.
"""

from __future__ import annotations

import os
import tempfile
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray, readonly
from fusevib.io.atomic import atomic_write_bytes, resolve_output
from fusevib.io.data import check_hdf5_opens
from fusevib.io.text import check_file_size

UFF_SUFFIXES = (".uff", ".unv")
NETCDF_SUFFIXES = (".nc", ".cdf", ".netcdf", ".h5")
#: Peak bytes of memory per byte of NetCDF data (arrays, their float copies, H assembled).
FRF_MEMORY_PER_BYTE = 8.0
LAYOUT = "fusevib-frf-1"


def read_frf(path: str | os.PathLike[str]) -> FrequencyResponse:
    """Read an FRF matrix from a universal file or a NetCDF file (by extension).

    Parameters
    ----------
    path : path-like
        ``.uff``/``.unv``: the FRF records (function type 4) of data set 58, see
        :func:`fusevib.io.uff.read_uff`. ``.nc`` (NetCDF-3 or NetCDF-4/HDF5): the layout of
        the module docstring.

    Returns
    -------
    FrequencyResponse
        Frequencies (Hz), shape (n_f,), and ``H``, shape (n_f, n_outputs, n_inputs).

    Raises
    ------
    ValidationError
        Naming the file: missing, unknown extension, unreadable, or without FRFs.
    """
    source = Path(path)
    if not source.is_file():
        raise ValidationError(f"file {str(source)!r} does not exist")
    suffix = source.suffix.lower()
    if suffix in UFF_SUFFIXES:
        from fusevib.io.uff import read_uff

        data = read_uff(source)
        if data.frf is None:
            kinds = sorted({str(f.function_type) for f in data.functions})
            held = f"data-set-58 records of types {', '.join(kinds)}" if kinds else "no functions"
            raise ValidationError(
                f"{source.name}: no FRF records (data set 58, function type 4); it holds {held}"
                + (", mode shapes" if data.modes is not None else "")
            )
        return data.frf
    if suffix in NETCDF_SUFFIXES:
        return _read_netcdf_frf(source)
    raise ValidationError(f"expected an FRF file (.uff, .unv or .nc), got {source.name!r}")


def open_netcdf(source: Path) -> Any:
    """Open a NetCDF-3 or NetCDF-4/HDF5 file with xarray, the engine chosen by its magic bytes.

    Parameters
    ----------
    source : Path
        The file.

    Returns
    -------
    xarray.Dataset
        Loaded into memory (the file is closed).

    Raises
    ------
    ValidationError
        If the file is neither, or cannot be read.
    """
    import xarray as xr

    check_file_size(source, bytes_per_file_byte=FRF_MEMORY_PER_BYTE, what="NetCDF")
    with source.open("rb") as handle:
        magic = handle.read(8)
    if magic.startswith(b"\x89HDF"):
        check_hdf5_opens(source)
        engine = "h5netcdf"
    elif magic.startswith(b"CDF"):
        engine = "scipy"
    else:
        raise ValidationError(f"{source.name} is not a NetCDF file (NetCDF-3 or NetCDF-4/HDF5)")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with xr.open_dataset(source, engine=engine, decode_times=False) as ds:
                return ds.load()
    except Exception as exc:  # h5py, h5netcdf and scipy raise many kinds on damaged files
        raise ValidationError(f"{source.name}: cannot read NetCDF: {exc}") from None


def _strings(values: Any) -> tuple[str, ...]:
    out = []
    for value in np.asarray(values).reshape(-1):
        out.append(value.decode() if isinstance(value, bytes) else str(value))
    return tuple(out)


def _read_netcdf_frf(source: Path) -> FrequencyResponse:
    ds = open_netcdf(source)
    for name in ("H_real", "H_imag", "frequency"):
        if name not in ds.variables:
            raise ValidationError(
                f"{source.name}: no variable {name!r}; expected an FRF in fusevib's NetCDF "
                "layout (frequency, H_real and H_imag of dimensions (frequency, output, input))"
            )
    dims = ("frequency", "output", "input")
    for name in ("H_real", "H_imag"):
        if tuple(ds[name].dims) != dims:
            raise ValidationError(
                f"{source.name}: variable {name!r} has dimensions {tuple(ds[name].dims)}; "
                f"expected {dims}"
            )
    H = np.asarray(ds["H_real"].values, dtype=float) + 1j * np.asarray(
        ds["H_imag"].values, dtype=float
    )
    f: FloatArray = np.asarray(ds["frequency"].values, dtype=float).reshape(-1)
    if not (np.all(np.isfinite(H)) and np.all(np.isfinite(f))):
        raise ValidationError(f"{source.name}: the FRF or its frequencies hold NaN or inf")
    if f.size and (np.any(f < 0.0) or np.any(np.diff(f) <= 0.0)):
        raise ValidationError(f"{source.name}: frequencies must be >= 0 Hz and increasing")
    n_out, n_in = H.shape[1], H.shape[2]
    outputs = (
        _strings(ds["output"].values)
        if "output" in ds.variables
        else tuple(f"y{i}" for i in range(n_out))
    )
    inputs = (
        _strings(ds["input"].values)
        if "input" in ds.variables
        else tuple(f"u{j}" for j in range(n_in))
    )
    out_units = (
        _strings(ds["output_units"].values) if "output_units" in ds.variables else ("",) * n_out
    )
    in_units = _strings(ds["input_units"].values) if "input_units" in ds.variables else ("",) * n_in
    if len(out_units) != n_out or len(in_units) != n_in:
        raise ValidationError(f"{source.name}: output_units/input_units do not match H's shape")
    return FrequencyResponse(
        frequencies_hz=readonly(f),
        H=readonly(H),
        output_names=outputs,
        input_names=inputs,
        output_units=out_units,
        input_units=in_units,
    )


def write_frf_netcdf(
    path: str | os.PathLike[str],
    frf: FrequencyResponse,
    *,
    coherence: FloatArray | None = None,
    attributes: dict[str, str | int | float] | None = None,
    overwrite: bool = False,
) -> None:
    """Write an FRF in the NetCDF layout of the module docstring (NetCDF-4/HDF5, h5netcdf).

    Parameters
    ----------
    path : path-like
        The file to write (atomically).
    frf : FrequencyResponse
        The FRF; ``H`` shape (n_f, n_outputs, n_inputs).
    coherence : ndarray, shape (n_f, n_outputs) or (n_f, n_outputs, n_inputs), optional
        Stored as the variable ``coherence``.
    attributes : dict, optional
        Global attributes (``estimator``, ``n_averages``, ...).
    overwrite : bool, default False
        Replace an existing file.

    Raises
    ------
    ValidationError
        If ``path`` exists without ``overwrite``, or ``coherence`` has the wrong shape.
    """
    import xarray as xr

    target = Path(path)
    resolve_output(target, "path")
    if target.exists() and not overwrite:
        raise ValidationError(f"path: {str(target)!r} exists; pass overwrite=True to replace it")
    from fusevib.io.uff import check_finite_frf

    H = np.asarray(frf.H)
    check_finite_frf(H, np.asarray(frf.frequencies_hz), "frf")
    n_f, n_out, n_in = H.shape
    out_units = tuple(frf.output_units) or ("",) * n_out
    in_units = tuple(frf.input_units) or ("",) * n_in
    variables: dict[str, Any] = {
        "H_real": (("frequency", "output", "input"), H.real),
        "H_imag": (("frequency", "output", "input"), H.imag),
        "output_units": (("output",), np.array(out_units, dtype=object)),
        "input_units": (("input",), np.array(in_units, dtype=object)),
    }
    if coherence is not None:
        gamma = np.asarray(coherence, dtype=float)
        if gamma.shape == (n_f, n_out):
            variables["coherence"] = (("frequency", "output"), gamma)
        elif gamma.shape == (n_f, n_out, n_in):
            variables["coherence"] = (("frequency", "output", "input"), gamma)
        else:
            raise ValidationError(
                f"coherence: expected shape ({n_f}, {n_out}) or ({n_f}, {n_out}, {n_in}), "
                f"got {gamma.shape}"
            )
    ds = xr.Dataset(
        variables,
        coords={
            "frequency": (
                "frequency",
                np.asarray(frf.frequencies_hz, dtype=float),
                {"units": "Hz"},
            ),
            "output": ("output", np.array(frf.output_names, dtype=object)),
            "input": ("input", np.array(frf.input_names, dtype=object)),
        },
        attrs={"layout": LAYOUT, **(attributes or {})},
    )
    with tempfile.TemporaryDirectory(prefix="fusevib-nc-") as tmp:
        scratch = Path(tmp) / "frf.nc"
        ds.to_netcdf(scratch, engine="h5netcdf", invalid_netcdf=False)
        content = scratch.read_bytes()
    atomic_write_bytes(target, content)
