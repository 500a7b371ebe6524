"""``fusevib frf-estimate, identify-frf``: FRFs from measured records, and state spaces from FRF files."""

from __future__ import annotations

from fusevib.cli.app import app  # noqa: F401  (commands register on it)
