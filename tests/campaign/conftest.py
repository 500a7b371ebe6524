"""Fixtures of the campaign tests: the session's dask cluster and a tiny campaign."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from fusevib.campaign.spec import CampaignSpec
from fusevib.campaign.spec_file import read_campaign

from . import cluster

#: A 6-element wing keeps each case's FE model and flight to a fraction of a second.
AIRCRAFT_TOML = """\
[wing]
n_elements = 6
"""

#: 2 seeds x 2 payloads x 2 layouts = 8 cases; one predictor per layout, trained on seed 1
#: without payload (2 training cases), scoring the 6 others.
CAMPAIGN_TOML = """\
[campaign]
seed = 11
task = "fit-and-score"

[aircraft]
file = "aircraft.toml"
n_modes = 6

[flight]
duration_s = 4.0
dt_s = 0.01

[sweep]
seed = [1, 2]
payload_kg = [0.0, 0.5]
patches = [2, 3]
order = [4]

[train]
seed = [1]
payload_kg = [0.0]

[predictor]
horizon = 8
"""


@pytest.fixture(scope="session")
def dask_scheduler() -> Iterator[str]:
    """Address of the session's dask scheduler (two workers)."""
    address = cluster.acquire()
    yield address
    cluster.release()


def write_campaign(folder: Path, text: str = CAMPAIGN_TOML) -> Path:
    """Write the tiny campaign and its aircraft into ``folder``; return the campaign file."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "aircraft.toml").write_text(AIRCRAFT_TOML)
    path = folder / "campaign.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="session")
def tiny_spec(tmp_path_factory: pytest.TempPathFactory) -> CampaignSpec:
    """The tiny fit-and-score campaign, parsed."""
    return read_campaign(write_campaign(tmp_path_factory.mktemp("tiny")))
