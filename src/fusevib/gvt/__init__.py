"""Ground vibration testing: FRF estimation, modal parameters, MAC and model updating.

Data flow: records -> :func:`estimate_frf` (H1, H2, Hv; windows) -> a
:class:`~fusevib.analysis.frequency.FrequencyResponse` (written as UFF or NetCDF by
:mod:`fusevib.io.uff` and :mod:`fusevib.io.frf_file`) -> :func:`extract_modes` (pLSCF or the
frequency-domain subspace method, with a stabilisation diagram) -> a :class:`ModeSet` ->
:func:`pair_modes` with the FE aircraft's :func:`fe_modes` by :func:`mac` ->
:func:`update_model` of the aircraft's TOML parameters.
"""

from fusevib.gvt.extraction import ModalExtraction, ModalMethod, extract_modes
from fusevib.gvt.fe_modes import SensorGeometry, fe_modes, simulate_gvt, wing_sensor_geometry
from fusevib.gvt.frf_estimate import EstimatedFrf, FrfEstimator, estimate_frf
from fusevib.gvt.modeset import ModeSet, dof_label, mac, parse_dof_label
from fusevib.gvt.pairing import ModePairing, pair_modes
from fusevib.gvt.stabilisation import StabilisationDiagram, plot_stabilisation
from fusevib.gvt.updating import IdentifiabilityError, UpdateResult, update_model
from fusevib.gvt.windows import Window, WindowKind

__all__ = [
    "EstimatedFrf",
    "FrfEstimator",
    "IdentifiabilityError",
    "ModalExtraction",
    "ModalMethod",
    "ModePairing",
    "ModeSet",
    "SensorGeometry",
    "StabilisationDiagram",
    "UpdateResult",
    "Window",
    "WindowKind",
    "dof_label",
    "estimate_frf",
    "extract_modes",
    "fe_modes",
    "mac",
    "pair_modes",
    "parse_dof_label",
    "plot_stabilisation",
    "simulate_gvt",
    "update_model",
    "wing_sensor_geometry",
]
