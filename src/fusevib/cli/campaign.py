"""``fusevib campaign``: many flights on a Dask cluster."""

from __future__ import annotations

from fusevib.cli.app import app  # noqa: F401  (commands register on it)
