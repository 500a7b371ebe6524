"""The campaign's results: one xarray Dataset in ``DIR/campaign.zarr``, written case by case.

The store is created up front from the spec: every case axis a dimension (in
:data:`~fusevib.campaign.spec.AXES` order, one value when the axis is not swept), plus
``dof``; the result variables are written lazily (no chunk is stored until its case is), so
what is not yet computed reads as NaN and ``done`` as false. Each finished case is written
into its region (``to_zarr(region=...)``) by the client process only, results first and
``done`` last, so an interruption at any point leaves a store whose ``done`` cases are
complete. The spec is kept as the ``spec`` attribute: a rerun compares it, and only the cases
not done are computed again.

Variables (dims: the eight case axes; ``(..., dof)`` where marked)::

    fit_percent (..., dof)  NRMSE fit (%) of the predictor on the case; NaN if none
    rms (..., dof)          RMS of each fuselage DOF over the record (m or rad)
    sensor_rms_v            RMS of the recorded patch voltages (V)
    predictor_order         the fitted predictor's order (NaN when none)
    training                a training case (fit-and-score)
    done                    the case is finished

Coordinates: the axes' values (``order`` 0 is automatic), ``n_patches`` along ``layout``
(patches per wing), ``dof``. Strings are stored as variable-length UTF-8 (object dtype), which
Zarr v3 specifies.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from fusevib import __version__
from fusevib.campaign.cases import Case, is_training, iter_cases
from fusevib.campaign.spec import AXES, CampaignSpec
from fusevib.campaign.task import CaseResult
from fusevib.core.exceptions import ValidationError

STORE_NAME = "campaign.zarr"
#: Cases per chunk along the fastest-varying case axes (at most; chunks never span more).
CHUNK_CASES = 256

_RESULTS = ("fit_percent", "rms", "sensor_rms_v", "predictor_order")


def _coordinate(values: tuple[Any, ...]) -> np.ndarray:
    if all(isinstance(v, str) for v in values):
        return np.array(values, dtype=object)
    return np.array(values)


def _chunks(shape: tuple[int, ...]) -> tuple[int, ...]:
    """Chunk sizes along the case axes: whole trailing axes up to :data:`CHUNK_CASES` cases."""
    chunks = [1] * len(shape)
    cases = 1
    for k in range(len(shape) - 1, -1, -1):
        take = max(1, min(shape[k], CHUNK_CASES // cases))
        chunks[k] = take
        cases *= take
        if take < shape[k]:
            break
    return tuple(chunks)


def template(spec: CampaignSpec) -> xr.Dataset:
    """Return the empty dataset of a campaign (results lazy, ``training`` and coordinates filled).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    xarray.Dataset
    """
    shape = spec.sweep.shape
    n_dof = len(spec.dofs)
    chunks = _chunks(shape)
    dims = (*AXES, "dof")
    training = np.zeros(shape, dtype=bool)
    for case in iter_cases(spec):
        training[case.index] = is_training(spec, case)
    coords: dict[str, Any] = {axis: _coordinate(spec.sweep.values(axis)) for axis in AXES} | {
        "dof": np.array(spec.dofs, dtype=object),
        "n_patches": ("layout", np.array([c.n_patches for c in spec.sweep.layout])),
    }

    import dask.array

    da: Any = dask.array

    def lazy(with_dof: bool) -> Any:
        full = (*shape, n_dof) if with_dof else shape
        block = (*chunks, n_dof) if with_dof else chunks
        return da.full(full, np.nan, chunks=block)

    ds = xr.Dataset(
        {
            "fit_percent": (dims, lazy(True), {"units": "%"}),
            "rms": (dims, lazy(True), {"units": "m or rad (rx, ry, rz)"}),
            "sensor_rms_v": (AXES, lazy(False), {"units": "V"}),
            "predictor_order": (AXES, lazy(False), {"description": "the fitted predictor's order"}),
            "training": (AXES, training),
            "done": (AXES, da.zeros(shape, dtype=bool, chunks=chunks)),
        },
        coords=coords,
        attrs={
            "title": "fusevib campaign",
            "task": spec.task.value,
            "spec": spec.to_json(),
            "spec_sha256": spec.digest,
            "tool": f"fusevib {__version__}",
            "order_note": "order 0 on the order axis: chosen automatically",
        },
    )
    ds["n_patches"].attrs["description"] = "patches per wing"
    return ds


def _encoding(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    shape = tuple(ds.sizes[a] for a in AXES)
    chunks = _chunks(shape)
    out: dict[str, dict[str, Any]] = {}
    for name, var in ds.data_vars.items():
        block = (*chunks, ds.sizes["dof"]) if "dof" in var.dims else chunks
        out[str(name)] = {"chunks": block}
    return out


def create_store(path: str | os.PathLike[str], spec: CampaignSpec) -> None:
    """Write the template of ``spec`` at ``path`` (no result chunk is written).

    Parameters
    ----------
    path : path-like
        The ``.zarr`` directory (must not exist).
    spec : CampaignSpec
        The campaign.
    """
    ds = template(spec)
    ds.to_zarr(Path(path), mode="w-", compute=False, encoding=_encoding(ds), consolidated=False)


def open_results(path: str | os.PathLike[str]) -> xr.Dataset:
    """Open a campaign store lazily (values read when used).

    Parameters
    ----------
    path : path-like
        The ``.zarr`` directory.

    Returns
    -------
    xarray.Dataset
    """
    ds: xr.Dataset = xr.open_zarr(Path(path), consolidated=False, chunks=None)
    return ds


def store_matches(path: str | os.PathLike[str], spec: CampaignSpec) -> bool | None:
    """Tell whether the store at ``path`` holds ``spec``'s campaign.

    Parameters
    ----------
    path : path-like
        The ``.zarr`` directory.
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    bool or None
        None when there is no store; False for another spec (or an unreadable store).
    """
    target = Path(path)
    if not target.exists():
        return None
    try:
        stored = open_results(target).attrs.get("spec")
    except (OSError, ValueError, KeyError):
        return False
    return bool(stored == spec.to_json())


def prepare_store(path: str | os.PathLike[str], spec: CampaignSpec, *, force: bool) -> bool:
    """Create the store, or check the one there against ``spec``.

    Parameters
    ----------
    path : path-like
        The ``.zarr`` directory.
    spec : CampaignSpec
        The campaign.
    force : bool
        Replace a store of a different spec (or an unreadable one) instead of refusing it.

    Returns
    -------
    bool
        True when an existing store of the same spec is resumed.
    """
    target = Path(path)
    matches = store_matches(target, spec)
    if matches:
        return True
    if matches is False:
        if not force:
            raise ValidationError(
                f"out: {str(target)!r} holds a campaign of a different spec; choose another "
                "directory, or use `force` to replace it"
            )
        shutil.rmtree(target)
    create_store(target, spec)
    return False


def done_mask(path: str | os.PathLike[str]) -> np.ndarray:
    """Return the ``done`` array (one bool per case, case axes) of a store."""
    return np.asarray(open_results(path)["done"].values, dtype=bool)


def write_result(path: str | os.PathLike[str], result: CaseResult) -> None:
    """Write one case's results into its region, then mark it done.

    Parameters
    ----------
    path : path-like
        The ``.zarr`` directory.
    result : CaseResult
        The case's results.
    """
    region = {axis: slice(i, i + 1) for axis, i in zip(AXES, result.index, strict=True)}
    one = (1,) * len(AXES)
    dims = (*AXES, "dof")
    part = xr.Dataset(
        {
            "fit_percent": (dims, np.asarray(result.fit_percent, dtype=float).reshape(*one, -1)),
            "rms": (dims, np.asarray(result.rms, dtype=float).reshape(*one, -1)),
            "sensor_rms_v": (AXES, np.full(one, result.sensor_rms_v)),
            "predictor_order": (AXES, np.full(one, result.order)),
        }
    )
    part.to_zarr(Path(path), region={**region, "dof": slice(None)}, consolidated=False)
    flag = xr.Dataset({"done": (AXES, np.ones(one, dtype=bool))})
    flag.to_zarr(Path(path), region=region, consolidated=False)


def pending_cases(spec: CampaignSpec, done: np.ndarray) -> list[Case]:
    """Return the cases of ``spec`` not yet done, in C order.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    done : ndarray of bool, case axes
        As :func:`done_mask` returns.

    Returns
    -------
    list of Case
    """
    return [case for case in iter_cases(spec) if not done[case.index]]
