"""The campaign's figures, drawn on :class:`matplotlib.figure.Figure` objects (no pyplot).

- ``fit_distribution``: the fit (or, fly-only, the RMS) of every scored case, per DOF;
- ``fit_vs_patches``: median and 5-95 % band of the fit against the patches per wing, when
  the campaign sweeps layouts;
- ``fit_vs_payload_kg`` and ``fit_vs_airspeed_m_s``: the same against payload mass and
  airspeed, when swept, the training values marked (fit-and-score).

:func:`campaign_figures` returns those that apply, by name; :func:`write_figures` saves them
as PNG into ``DIR/figures``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from fusevib.campaign.summary import scored_values
from fusevib.report.plots import PALETTE, save_png


def fit_distribution(ds: xr.Dataset) -> Figure:
    """Draw the distribution of the fit (RMS for fly-only) of the scored cases, per DOF.

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset.

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(7.0, 3.6), layout="constrained")
    ax = fig.add_subplot()
    dofs = [str(d) for d in ds["dof"].values]
    data = [scored_values(ds, d)[1] for d in dofs]
    quantity = scored_values(ds, dofs[0])[0]
    shown = [(d, v) for d, v in zip(dofs, data, strict=True) if v.size]
    if shown:
        ax.boxplot(
            [v for _, v in shown],
            tick_labels=[f"{d} (n={v.size})" for d, v in shown],
            whis=(5.0, 95.0),
        )
    ax.set_ylabel("fit (%)" if quantity == "fit_percent" else "RMS (m or rad)")
    ax.set_title("Fit of every scored case, per DOF (whiskers 5-95 %)")
    ax.grid(True, alpha=0.3)
    return fig


def fit_against(ds: xr.Dataset, axis: str, *, coordinate: str | None = None) -> Figure:
    """Draw the median fit and its 5-95 % band against one axis, per DOF.

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset.
    axis : str
        The case axis (``"layout"``, ``"payload_kg"``, ``"airspeed_m_s"``, ...).
    coordinate : str, optional
        A coordinate along ``axis`` to plot against instead of its values (``"n_patches"``).

    Returns
    -------
    Figure
    """
    fig = Figure(figsize=(7.0, 3.6), layout="constrained")
    ax = fig.add_subplot()
    x = np.asarray(ds[coordinate or axis].values, dtype=float)
    order = np.argsort(x, kind="stable")
    for k, dof in enumerate(str(d) for d in ds["dof"].values):
        stats = np.full((x.size, 3), np.nan)
        for i in range(x.size):
            values = scored_values(ds.isel({axis: [i]}), dof)[1]
            if values.size:
                stats[i] = np.percentile(values, [5.0, 50.0, 95.0])
        if not np.isfinite(stats[:, 1]).any():
            continue
        color = PALETTE[k % len(PALETTE)]
        ax.plot(x[order], stats[order, 1], "o-", color=color, label=f"{dof} median")
        ax.fill_between(x[order], stats[order, 0], stats[order, 2], color=color, alpha=0.15)
    trained = dict(json.loads(ds.attrs["spec"]).get("train", []))
    label = {
        "n_patches": "patches per wing",
        "payload_kg": "payload mass (kg)",
        "airspeed_m_s": "airspeed (m/s)",
    }.get(coordinate or axis, coordinate or axis)
    for value in trained.get(axis, []):
        ax.axvline(float(value), color="0.4", linestyle=":", linewidth=1.0)
    if axis in trained:
        ax.plot([], [], ":", color="0.4", label="trained at")
    ax.set_xlabel(label)
    ax.set_ylabel("fit (%)")
    ax.set_title(f"Fit against {label} (band: 5-95 % of the cases)")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize="small")
    return fig


def campaign_figures(ds: xr.Dataset) -> dict[str, Figure]:
    """Return the figures that apply to this campaign, by file stem.

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset.

    Returns
    -------
    dict of str to Figure
    """
    figures = {"fit_distribution": fit_distribution(ds)}
    if ds.attrs.get("task") == "fly":
        return figures
    if ds.sizes["layout"] > 1:
        figures["fit_vs_patches"] = fit_against(ds, "layout", coordinate="n_patches")
    for axis in ("payload_kg", "airspeed_m_s"):
        if ds.sizes[axis] > 1:
            figures[f"fit_vs_{axis}"] = fit_against(ds, axis)
    return figures


def write_figures(ds: xr.Dataset, out_dir: str | os.PathLike[str]) -> tuple[Path, ...]:
    """Save :func:`campaign_figures` as ``out_dir/figures/<name>.png``.

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset.
    out_dir : path-like
        The campaign directory.

    Returns
    -------
    tuple of Path
        The files written.
    """
    folder = Path(out_dir) / "figures"
    folder.mkdir(exist_ok=True)
    paths = []
    for name, fig in campaign_figures(ds).items():
        path = folder / f"{name}.png"
        save_png(fig, path)
        paths.append(path)
    return tuple(paths)
