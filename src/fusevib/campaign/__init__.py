"""Campaigns: many flights across conditions, layouts and predictor settings, on Dask.

A campaign (CAMPAIGN.toml, :mod:`fusevib.campaign.spec`) sweeps seeds, turbulence severity,
airspeed, altitude, payload mass, patch layouts and predictor settings; each case is a pure
task (:mod:`fusevib.campaign.task`) run on a ``dask.distributed`` cluster
(:mod:`fusevib.campaign.run`), its results written into one xarray Dataset in Zarr
(:mod:`fusevib.campaign.store`), then summarised (:mod:`fusevib.campaign.summary`) and
plotted (:mod:`fusevib.campaign.figures`).
"""
