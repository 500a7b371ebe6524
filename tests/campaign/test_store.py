"""The Zarr store: the template's layout, region writes, resumption checks."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from fusevib.campaign.cases import iter_cases
from fusevib.campaign.spec import AXES, CampaignSpec
from fusevib.campaign.store import (
    _chunks,
    done_mask,
    open_results,
    pending_cases,
    prepare_store,
    store_matches,
    write_result,
)
from fusevib.campaign.task import CaseResult
from fusevib.core.exceptions import ValidationError


def test_chunks_hold_whole_trailing_axes_up_to_the_bound() -> None:
    assert _chunks((2, 1, 1, 1, 2, 2, 1, 1)) == (2, 1, 1, 1, 2, 2, 1, 1)
    assert _chunks((1000, 1, 1, 1, 3, 3, 1, 1)) == (28, 1, 1, 1, 3, 3, 1, 1)  # 28 * 9 <= 256
    assert _chunks((10, 1, 1, 1, 1, 1, 1, 600)) == (1, 1, 1, 1, 1, 1, 1, 256)


def test_the_template_is_nan_and_not_done(tiny_spec: CampaignSpec, tmp_path: Path) -> None:
    store = tmp_path / "campaign.zarr"
    assert store_matches(store, tiny_spec) is None
    assert prepare_store(store, tiny_spec, force=False) is False
    ds = open_results(store)
    assert tuple(ds["fit_percent"].dims) == (*AXES, "dof")
    assert tuple(ds["done"].dims) == AXES
    assert np.isnan(ds["fit_percent"].values).all()
    assert np.isnan(ds["rms"].values).all()
    assert not ds["done"].values.any()
    assert json.loads(ds.attrs["spec"])["seed"] == 11
    assert ds.attrs["task"] == "fit-and-score"
    assert list(ds["dof"].values) == ["z", "rx", "ry"]
    assert ds["training"].values.sum() == 2
    # No result chunk is stored before its case is written (only the training flags are).
    assert not [p for p in (store / "fit_percent").rglob("c/*") if p.is_file()]
    assert prepare_store(store, tiny_spec, force=False) is True


def test_a_case_is_written_into_its_region_only(tiny_spec: CampaignSpec, tmp_path: Path) -> None:
    store = tmp_path / "campaign.zarr"
    prepare_store(store, tiny_spec, force=False)
    case = list(iter_cases(tiny_spec))[5]
    result = CaseResult(
        case.index, np.array([90.0, 91.0, np.nan]), np.array([1e-3, 2e-3, 3e-3]), 0.5, 4.0
    )
    write_result(store, result)
    ds = open_results(store)
    at = dict(zip(AXES, case.index, strict=True))
    np.testing.assert_array_equal(ds["fit_percent"].isel(at).values, [90.0, 91.0, np.nan])
    np.testing.assert_array_equal(ds["rms"].isel(at).values, [1e-3, 2e-3, 3e-3])
    assert float(ds["sensor_rms_v"].isel(at)) == 0.5
    assert float(ds["predictor_order"].isel(at)) == 4.0
    done = done_mask(store)
    assert done.sum() == 1
    assert done[case.index]
    others = np.ones(done.shape, dtype=bool)
    others[case.index] = False
    assert np.isnan(ds["fit_percent"].values[others]).all()
    pending = pending_cases(tiny_spec, done)
    assert len(pending) == 7
    assert case not in pending


def test_a_store_of_another_spec_is_refused_or_replaced(
    tiny_spec: CampaignSpec, tmp_path: Path
) -> None:
    store = tmp_path / "campaign.zarr"
    prepare_store(store, tiny_spec, force=False)
    other = dataclasses.replace(tiny_spec, seed=12)
    assert store_matches(store, other) is False
    with pytest.raises(ValidationError, match=r"holds a campaign of a different spec"):
        prepare_store(store, other, force=False)
    assert store_matches(store, tiny_spec) is True
    assert prepare_store(store, other, force=True) is False
    assert store_matches(store, other) is True
    (tmp_path / "broken.zarr").mkdir()
    assert store_matches(tmp_path / "broken.zarr", tiny_spec) is False
