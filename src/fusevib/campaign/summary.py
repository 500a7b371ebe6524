"""The campaign's summary table: per DOF, the median and 5th / 95th percentiles, and the count.

For a campaign that fits or scores predictors the table is of ``fit_percent`` over the scored
cases (done, not training, the DOF moved); for a fly-only campaign, of the DOFs' ``rms``.
Percentiles are numpy's default (linear interpolation between order statistics). The table
is written as CSV and as a markdown table (``summary.csv``, ``summary.md``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from fusevib.io.atomic import atomic_write_text


@dataclass(frozen=True)
class SummaryRow:
    """One DOF's distribution over the campaign's cases.

    Attributes
    ----------
    dof : str
        The fuselage DOF.
    quantity : str
        ``"fit_percent"`` (%) or ``"rms"`` (m or rad).
    median, p5, p95 : float
        Median and 5th / 95th percentiles (NaN when there is no value).
    count : int
        Values summarised.
    """

    dof: str
    quantity: str
    median: float
    p5: float
    p95: float
    count: int


def scored_values(ds: xr.Dataset, dof: str) -> tuple[str, np.ndarray]:
    """Return the quantity summarised and its finite values over the scored cases for one DOF.

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset.
    dof : str
        One of its ``dof`` values.

    Returns
    -------
    quantity : str
        ``"rms"`` for a fly-only campaign, else ``"fit_percent"``.
    values : ndarray, shape (n,)
        One per case kept, in C order of the case axes.
    """
    quantity = "rms" if ds.attrs.get("task") == "fly" else "fit_percent"
    keep = np.asarray(ds["done"].values, dtype=bool) & ~np.asarray(ds["training"].values)
    values = np.asarray(ds[quantity].sel(dof=dof).values, dtype=float)[keep]
    return quantity, values[np.isfinite(values)]


def summarise(ds: xr.Dataset) -> list[SummaryRow]:
    """Summarise a campaign dataset, one row per DOF.

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset (:func:`fusevib.campaign.store.open_results`).

    Returns
    -------
    list of SummaryRow
    """
    rows = []
    for dof in ds["dof"].values:
        quantity, values = scored_values(ds, str(dof))
        if values.size:
            p5, median, p95 = (float(v) for v in np.percentile(values, [5.0, 50.0, 95.0]))
        else:
            p5 = median = p95 = float("nan")
        rows.append(SummaryRow(str(dof), quantity, median, p5, p95, int(values.size)))
    return rows


def _number(value: float) -> str:
    return "" if not np.isfinite(value) else f"{value:.6g}"


def summary_csv(rows: list[SummaryRow]) -> str:
    """Return the rows as CSV text (header ``dof,quantity,median,p5,p95,count``)."""
    lines = ["dof,quantity,median,p5,p95,count"]
    for r in rows:
        values = ",".join(_number(v) for v in (r.median, r.p5, r.p95))
        lines.append(f"{r.dof},{r.quantity},{values},{r.count}")
    return "\n".join(lines) + "\n"


def summary_markdown(rows: list[SummaryRow]) -> str:
    """Return the rows as a markdown table."""
    unit = "%" if rows and rows[0].quantity == "fit_percent" else "m or rad"
    what = "fit" if unit == "%" else "RMS"
    lines = [
        f"| DOF | median {what} ({unit}) | 5th percentile | 95th percentile | cases |",
        "|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        cells = " | ".join(_number(v) or "-" for v in (r.median, r.p5, r.p95))
        lines.append(f"| {r.dof} | {cells} | {r.count} |")
    return "\n".join(lines) + "\n"


def write_summary(ds: xr.Dataset, out_dir: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Write ``summary.csv`` and ``summary.md`` into ``out_dir`` (atomically).

    Parameters
    ----------
    ds : xarray.Dataset
        A campaign dataset.
    out_dir : path-like
        The campaign directory.

    Returns
    -------
    tuple of Path
        The two files.
    """
    rows = summarise(ds)
    target = Path(out_dir)
    csv, md = target / "summary.csv", target / "summary.md"
    atomic_write_text(csv, summary_csv(rows))
    atomic_write_text(md, summary_markdown(rows))
    return csv, md
