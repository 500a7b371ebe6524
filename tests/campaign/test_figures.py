"""Figures: the distribution per DOF, and fit against patches, payload and airspeed."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from fusevib.campaign.figures import campaign_figures, fit_against, write_figures


def dataset() -> xr.Dataset:
    seeds, payloads, layouts = 4, 2, 3
    fits = np.empty((seeds, 1, payloads, layouts, 2))
    for k in range(layouts):
        fits[:, :, :, k, :] = 80.0 + 5.0 * k + np.arange(seeds)[:, None, None, None]
    dims = ("seed", "airspeed_m_s", "payload_kg", "layout")
    training = np.zeros(fits.shape[:-1], dtype=bool)
    training[0, 0, 0, :] = True
    return xr.Dataset(
        {
            "fit_percent": ((*dims, "dof"), fits),
            "rms": ((*dims, "dof"), fits / 1e3),
            "training": (dims, training),
            "done": (dims, np.ones_like(training)),
        },
        coords={
            "seed": np.arange(seeds),
            "airspeed_m_s": [25.0],
            "payload_kg": np.arange(payloads, dtype=float),
            "layout": [f"uniform-{4 * 2**k}" for k in range(layouts)],
            "n_patches": ("layout", [4 * 2**k for k in range(layouts)]),
            "dof": ["z", "ry"],
        },
        attrs={"task": "fit-and-score", "spec": json.dumps({"train": [["payload_kg", [0.0]]]})},
    )


def test_the_figures_that_apply() -> None:
    ds = dataset()
    assert sorted(campaign_figures(ds)) == [
        "fit_distribution",
        "fit_vs_patches",
        "fit_vs_payload_kg",
    ]
    fly = ds.assign_attrs(task="fly")
    assert sorted(campaign_figures(fly)) == ["fit_distribution"]


def test_fit_against_patches_draws_the_medians() -> None:
    fig = fit_against(dataset(), "layout", coordinate="n_patches")
    (ax,) = fig.axes
    lines = [line for line in ax.get_lines() if line.get_label().endswith("median")]
    assert [line.get_label() for line in lines] == ["z median", "ry median"]
    np.testing.assert_array_equal(lines[0].get_xdata(), [4.0, 8.0, 16.0])
    # Scored cases of layout k: seeds 1..3 at payload 0 and seeds 0..3 at payload 1, fits
    # 80 + 5 k + seed: values 1, 2, 3, 0, 1, 2, 3 (+ 80 + 5 k), whose median is 2.
    np.testing.assert_array_equal(lines[0].get_ydata(), [82.0, 87.0, 92.0])
    assert ax.get_xlabel() == "patches per wing"


def test_the_training_payload_is_marked(tmp_path: Path) -> None:
    fig = fit_against(dataset(), "payload_kg")
    (ax,) = fig.axes
    marks = [line for line in ax.get_lines() if line.get_linestyle() == ":"]
    assert any(list(line.get_xdata()) == [0.0, 0.0] for line in marks)
    paths = write_figures(dataset(), tmp_path)
    assert sorted(p.name for p in paths) == [
        "fit_distribution.png",
        "fit_vs_patches.png",
        "fit_vs_payload_kg.png",
    ]
    assert all(p.read_bytes().startswith(b"\x89PNG") for p in paths)
