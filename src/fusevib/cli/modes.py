"""``fusevib modes``: modal parameters from measured FRFs."""

from __future__ import annotations

from fusevib.cli.app import app  # noqa: F401  (commands register on it)
