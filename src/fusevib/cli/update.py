"""``fusevib update``: bring an aircraft TOML into agreement with a ground vibration test."""

from __future__ import annotations

from fusevib.cli.app import app  # noqa: F401  (commands register on it)
