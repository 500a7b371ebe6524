"""fusevib: predict a small aircraft's fuselage vibration from strain sensors on its wings.

The package is organised by stage, and data flows one way:
structure -> loads -> analysis (responses) -> sensing -> identification -> prediction -> report.

All quantities are SI (m, kg, s, N, rad) unless a name says otherwise (``_hz``, ``_deg``).
Arrays of signals are ``(n_samples, n_channels)``, time first.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("fusevib")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0"

__all__ = ["__version__"]
