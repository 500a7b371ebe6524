"""The summary table: median and 5th / 95th percentiles of the scored cases, per DOF.

Truth: for the values 1, 2, ..., 100 numpy's default (linear) percentile p is
1 + 99 p / 100: 5.95, 50.5 and 95.05.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from fusevib.campaign.summary import summarise, summary_csv, summary_markdown, write_summary


def synthetic(task: str = "fit-and-score") -> xr.Dataset:
    """100 scored cases with fits 1..100 (z) and 101..200 (rx), plus excluded ones."""
    n = 104
    fits = np.full((n, 2), np.nan)
    fits[:100, 0] = np.arange(1.0, 101.0)
    fits[:100, 1] = np.arange(101.0, 201.0)
    fits[100:, :] = 1e6  # excluded: training (100, 101) or not done (102, 103)
    training = np.zeros(n, dtype=bool)
    training[100:102] = True
    done = np.ones(n, dtype=bool)
    done[102:] = False
    fits[5, 1] = np.nan  # rx did not move in one case: 99 values
    return xr.Dataset(
        {
            "fit_percent": (("seed", "dof"), fits),
            "rms": (("seed", "dof"), fits / 1000.0),
            "training": ("seed", training),
            "done": ("seed", done),
        },
        coords={"seed": np.arange(n), "dof": ["z", "rx"]},
        attrs={"task": task, "spec": json.dumps({"train": []})},
    )


def test_percentiles_of_the_scored_cases() -> None:
    z, rx = summarise(synthetic())
    assert (z.dof, z.quantity, z.count) == ("z", "fit_percent", 100)
    assert (z.p5, z.median, z.p95) == (5.95, 50.5, 95.05)
    assert rx.count == 99
    # 99 values v_0..v_98 = 101..105, 107..200 (v_k = 102 + k from k = 5); percentile p sits
    # at position 98 p / 100: p5 at 4.9 -> 105 + 0.9 * 2 = 106.8; the median at 49 -> 151;
    # p95 at 93.1 -> 195 + 0.1 * 1 = 195.1.
    assert rx.median == 151.0
    assert rx.p5 == pytest.approx(106.8, rel=1e-15)
    assert rx.p95 == pytest.approx(195.1, rel=1e-15)


def test_fly_only_summarises_the_rms() -> None:
    z, _ = summarise(synthetic("fly"))
    assert z.quantity == "rms"
    assert z.median == 50.5 / 1000.0


def test_tables_are_written(tmp_path: Path) -> None:
    rows = summarise(synthetic())
    assert summary_csv(rows).splitlines() == [
        "dof,quantity,median,p5,p95,count",
        "z,fit_percent,50.5,5.95,95.05,100",
        "rx,fit_percent,151,106.8,195.1,99",
    ]
    assert "| z | 50.5 | 5.95 | 95.05 | 100 |" in summary_markdown(rows)
    csv, md = write_summary(synthetic(), tmp_path)
    assert csv.read_text() == summary_csv(rows)
    assert md.read_text() == summary_markdown(rows)
