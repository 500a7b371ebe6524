"""Campaigns: many flights across conditions, layouts and predictor settings, on Dask.

A campaign (CAMPAIGN.toml, :mod:`fusevib.campaign.spec_file`) sweeps seeds, turbulence severity,
airspeed, altitude, payload mass, patch layouts and predictor settings; each case is a pure
task (:mod:`fusevib.campaign.task`) run on a ``dask.distributed`` cluster
(:mod:`fusevib.campaign.run`), its results written into one xarray Dataset in Zarr
(:mod:`fusevib.campaign.store`), then summarised (:mod:`fusevib.campaign.summary`) and
plotted (:mod:`fusevib.campaign.figures`).
"""

from typing import Any

from fusevib.campaign.cases import Case, case_seeds, iter_cases
from fusevib.campaign.example import EXAMPLE_TOML, example_campaign
from fusevib.campaign.run import CampaignResult, run_campaign
from fusevib.campaign.spec import CampaignSpec, TaskKind
from fusevib.campaign.spec_file import parse_campaign, read_campaign
from fusevib.campaign.store import open_results
from fusevib.campaign.summary import SummaryRow, summarise

__all__ = [
    "EXAMPLE_TOML",
    "CampaignResult",
    "CampaignSpec",
    "Case",
    "SummaryRow",
    "TaskKind",
    "campaign_figures",
    "case_seeds",
    "example_campaign",
    "iter_cases",
    "open_results",
    "parse_campaign",
    "read_campaign",
    "run_campaign",
    "summarise",
]


def __getattr__(name: str) -> Any:
    """Import :func:`~fusevib.campaign.figures.campaign_figures` (matplotlib) on first use."""
    if name == "campaign_figures":
        from fusevib.campaign.figures import campaign_figures

        return campaign_figures
    raise AttributeError(f"module 'fusevib.campaign' has no attribute {name!r}")
