"""fusevib: predict a small aircraft's fuselage vibration from strain sensors on its wings.

``import fusevib as fv`` gives every name a user scripts with (``docs/api.md`` lists them):

>>> import fusevib as fv                                                     # doctest: +SKIP
>>> flight = fv.Flight(fv.default_aircraft())                                # doctest: +SKIP
>>> record = flight.fly(fv.Turbulence(), duration_s=60.0, dt=0.005, seed=1)  # doctest: +SKIP
>>> predictor = fv.FuselagePredictor().fit(record.sensors, record.fuselage)  # doctest: +SKIP

The package is organised by stage, and data flows one way:
structure -> loads -> analysis (responses) -> sensing -> identification -> prediction ->
report; :class:`Flight` is the scenario that joins the first four. The names load their
modules on first use, so that ``import fusevib`` (and the command line) start fast and the
plotting, command-line and python-control libraries are imported only when used.

All quantities are SI (m, kg, s, N, rad) unless a name says otherwise (``_hz``, ``_deg``).
Arrays of signals are ``(n_samples, n_channels)``, time first.
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING, Any

try:
    __version__ = version("fusevib")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0"

if TYPE_CHECKING:
    from fusevib.aero.flutter import FlutterResult, flutter_sweep
    from fusevib.aero.indicial import (
        KUSSNER_SEARS_SPARKS,
        WAGNER_JONES,
        IndicialApproximation,
        sears,
        theodorsen,
    )
    from fusevib.aero.section_flutter import flutter_p, flutter_pk
    from fusevib.aero.strip import AeroelasticWing, GustModel, LiftModel, aeroelastic_wing
    from fusevib.aero.typical_section import TypicalSection, divergence_speed, section_state_space
    from fusevib.analysis.aircraft_response import (
        AircraftLoadCase,
        aircraft_state_space,
        static_response,
    )
    from fusevib.analysis.frequency import (
        FrequencyResponse,
        FrfQuantity,
        frf_full,
        frf_modal,
        frf_state_space,
    )
    from fusevib.analysis.modal import ModalResult, modal_analysis
    from fusevib.analysis.modal_recursion import ModalRecursion
    from fusevib.analysis.state_space import ResponseQuantity, structural_state_space
    from fusevib.analysis.transient import (
        Hold,
        SimulationResult,
        discretize,
        simulate,
        simulate_many,
    )
    from fusevib.campaign.example import example_campaign
    from fusevib.campaign.run import CampaignResult, run_campaign
    from fusevib.campaign.spec import CampaignSpec, TaskKind
    from fusevib.campaign.spec_file import read_campaign
    from fusevib.core.base import clone
    from fusevib.core.exceptions import (
        DimensionError,
        FusevibError,
        ModelError,
        NotFittedError,
        ValidationError,
    )
    from fusevib.core.fuselage import FUSELAGE_DOFS, FuselageDOF
    from fusevib.core.signals import TimeSignals
    from fusevib.core.statespace import StateSpaceModel
    from fusevib.core.structural import StructuralModel
    from fusevib.flight.aircraft import FlyingAircraft, flying_aircraft
    from fusevib.flight.atmosphere import Atmosphere, isa
    from fusevib.flight.flutter import aircraft_flutter_sweep, flight_flutter_sweep
    from fusevib.flight.gust_delay import pade_delay
    from fusevib.flight.modes import FlightMode, FlightModeKind, flight_modes
    from fusevib.flight.stability import (
        StabilityDerivatives,
        dutch_roll_roots,
        roll_subsidence_root,
        short_period_roots,
        stability_derivatives,
    )
    from fusevib.flight.trim import Trim
    from fusevib.gvt.extraction import ModalExtraction, ModalMethod, extract_modes
    from fusevib.gvt.fe_modes import SensorGeometry, fe_modes, simulate_gvt, wing_sensor_geometry
    from fusevib.gvt.frf_estimate import EstimatedFrf, FrfEstimator, estimate_frf
    from fusevib.gvt.modeset import ModeSet, mac
    from fusevib.gvt.pairing import ModePairing, pair_modes
    from fusevib.gvt.stabilisation import StabilisationDiagram, plot_stabilisation
    from fusevib.gvt.updating import IdentifiabilityError, UpdateResult, update_model
    from fusevib.gvt.windows import Window, WindowKind
    from fusevib.identification.conversion import ContinuousMethod, modal_parameters, to_continuous
    from fusevib.identification.estimator import OrderCriterion, OrderLimitWarning, SubspaceID
    from fusevib.identification.frequency import identify_frf
    from fusevib.identification.metrics import compare, fit_percent
    from fusevib.identification.pem import Criterion, refine
    from fusevib.identification.subspace import StabilityWarning, SubspaceMethod
    from fusevib.io.aircraft_file import default_aircraft, read_aircraft
    from fusevib.io.data import read_signals
    from fusevib.io.frf_file import read_frf, write_frf_netcdf
    from fusevib.io.layout_file import SensorLayout, read_layout, read_sensing
    from fusevib.io.models import StoredModel, read_model, write_model
    from fusevib.io.tables import write_signals_csv
    from fusevib.io.uff import UffData, read_uff, write_uff
    from fusevib.loads.disturbance import DiscreteGust, Turbulence
    from fusevib.loads.gusts import GustDirection
    from fusevib.loads.turbulence import Severity, Specification, SpectrumModel
    from fusevib.prediction.predictor import FuselagePredictor, default_estimator
    from fusevib.presets import get_preset, thesis_3dof
    from fusevib.scenario.flight import DEFAULT_CHAIN, Flight
    from fusevib.scenario.free_flight import FreeFlight, FreeFlightRecord
    from fusevib.scenario.record import FlightRecord, read_flight
    from fusevib.sensing.electronics import ChargeAmplifier, MeasurementChain
    from fusevib.sensing.imu import Imu
    from fusevib.sensing.piezo import (
        ChordEdge,
        PatchLayout,
        chordwise_layout,
        wing_chordwise_voltages,
    )
    from fusevib.sensing.placement import (
        Placement,
        PlacementMethod,
        greedy_placement,
        held_out_fit,
        qr_placement,
        uniform_layout,
    )
    from fusevib.sensing.reconstruction import Boundary, reconstruct
    from fusevib.sensing.strain_gauge import BridgeKind, SensorKind, StrainGaugeBridge
    from fusevib.sensing.tail_gauge import TailGauges
    from fusevib.structure.aircraft import (
        AircraftConfig,
        FlightCondition,
        FuselageConfig,
        LiftingSurface,
        PointMass,
        SectionProperties,
        SolidSection,
        SupportKind,
        SupportsConfig,
        WingConfig,
        WingStructure,
    )
    from fusevib.structure.damping import ModalDamping, RayleighDamping
    from fusevib.structure.fe.aircraft_model import AircraftModel, build_aircraft
    from fusevib.structure.lumped import GROUND, Dashpot, Spring, lumped_model

#: Where each public name lives (module under ``fusevib``), in the order of ``docs/api.md``.
_HOMES: dict[str, str] = {
    # the scenario
    "Flight": "scenario.flight",
    "FlightRecord": "scenario.record",
    "FreeFlight": "scenario.free_flight",
    "FreeFlightRecord": "scenario.free_flight",
    "read_flight": "scenario.record",
    # the aircraft
    "AircraftConfig": "structure.aircraft",
    "WingConfig": "structure.aircraft",
    "SectionProperties": "structure.aircraft",
    "SolidSection": "structure.aircraft",
    "WingStructure": "structure.aircraft",
    "FuselageConfig": "structure.aircraft",
    "SupportsConfig": "structure.aircraft",
    "SupportKind": "structure.aircraft",
    "PointMass": "structure.aircraft",
    "LiftingSurface": "structure.aircraft",
    "FlightCondition": "structure.aircraft",
    "default_aircraft": "io.aircraft_file",
    "read_aircraft": "io.aircraft_file",
    "build_aircraft": "structure.fe.aircraft_model",
    "AircraftModel": "structure.fe.aircraft_model",
    "FuselageDOF": "core.fuselage",
    "FUSELAGE_DOFS": "core.fuselage",
    "lumped_model": "structure.lumped",
    "Spring": "structure.lumped",
    "Dashpot": "structure.lumped",
    "GROUND": "structure.lumped",
    "ModalDamping": "structure.damping",
    "RayleighDamping": "structure.damping",
    "thesis_3dof": "presets",
    "get_preset": "presets",
    # loads
    "Turbulence": "loads.disturbance",
    "DiscreteGust": "loads.disturbance",
    "Severity": "loads.turbulence",
    "SpectrumModel": "loads.turbulence",
    "Specification": "loads.turbulence",
    "GustDirection": "loads.gusts",
    "AircraftLoadCase": "analysis.aircraft_response",
    # responses
    "modal_analysis": "analysis.modal",
    "ModalResult": "analysis.modal",
    "structural_state_space": "analysis.state_space",
    "aircraft_state_space": "analysis.aircraft_response",
    "static_response": "analysis.aircraft_response",
    "ResponseQuantity": "analysis.state_space",
    "simulate": "analysis.transient",
    "simulate_many": "analysis.transient",
    "ModalRecursion": "analysis.modal_recursion",
    "SimulationResult": "analysis.transient",
    "discretize": "analysis.transient",
    "Hold": "analysis.transient",
    "frf_state_space": "analysis.frequency",
    "frf_modal": "analysis.frequency",
    "frf_full": "analysis.frequency",
    "FrequencyResponse": "analysis.frequency",
    "FrfQuantity": "analysis.frequency",
    # sensing
    "PatchLayout": "sensing.piezo",
    "read_layout": "io.layout_file",
    "MeasurementChain": "sensing.electronics",
    "ChargeAmplifier": "sensing.electronics",
    "StrainGaugeBridge": "sensing.strain_gauge",
    "Imu": "sensing.imu",
    "TailGauges": "sensing.tail_gauge",
    "ChordEdge": "sensing.piezo",
    "chordwise_layout": "sensing.piezo",
    "wing_chordwise_voltages": "sensing.piezo",
    "BridgeKind": "sensing.strain_gauge",
    "SensorKind": "sensing.strain_gauge",
    "read_sensing": "io.layout_file",
    "SensorLayout": "io.layout_file",
    "DEFAULT_CHAIN": "scenario.flight",
    "reconstruct": "sensing.reconstruction",
    "Boundary": "sensing.reconstruction",
    "qr_placement": "sensing.placement",
    "greedy_placement": "sensing.placement",
    "held_out_fit": "sensing.placement",
    "uniform_layout": "sensing.placement",
    "Placement": "sensing.placement",
    "PlacementMethod": "sensing.placement",
    # identification
    "SubspaceID": "identification.estimator",
    "SubspaceMethod": "identification.subspace",
    "OrderCriterion": "identification.estimator",
    "refine": "identification.pem",
    "Criterion": "identification.pem",
    "identify_frf": "identification.frequency",
    "compare": "identification.metrics",
    "fit_percent": "identification.metrics",
    "modal_parameters": "identification.conversion",
    "to_continuous": "identification.conversion",
    "ContinuousMethod": "identification.conversion",
    # prediction
    "FuselagePredictor": "prediction.predictor",
    "default_estimator": "prediction.predictor",
    "clone": "core.base",
    # campaigns
    "CampaignSpec": "campaign.spec",
    "TaskKind": "campaign.spec",
    "read_campaign": "campaign.spec_file",
    "run_campaign": "campaign.run",
    "CampaignResult": "campaign.run",
    "example_campaign": "campaign.example",
    # aeroelasticity
    "aeroelastic_wing": "aero.strip",
    "AeroelasticWing": "aero.strip",
    "LiftModel": "aero.strip",
    "GustModel": "aero.strip",
    "flutter_sweep": "aero.flutter",
    "FlutterResult": "aero.flutter",
    "TypicalSection": "aero.typical_section",
    "section_state_space": "aero.typical_section",
    "divergence_speed": "aero.typical_section",
    "flutter_p": "aero.section_flutter",
    "flutter_pk": "aero.section_flutter",
    "theodorsen": "aero.indicial",
    "sears": "aero.indicial",
    "IndicialApproximation": "aero.indicial",
    "WAGNER_JONES": "aero.indicial",
    "KUSSNER_SEARS_SPARKS": "aero.indicial",
    # flight
    "flying_aircraft": "flight.aircraft",
    "FlyingAircraft": "flight.aircraft",
    "Trim": "flight.trim",
    "flight_modes": "flight.modes",
    "FlightMode": "flight.modes",
    "FlightModeKind": "flight.modes",
    "flight_flutter_sweep": "flight.flutter",
    "aircraft_flutter_sweep": "flight.flutter",
    "pade_delay": "flight.gust_delay",
    "isa": "flight.atmosphere",
    "Atmosphere": "flight.atmosphere",
    "stability_derivatives": "flight.stability",
    "StabilityDerivatives": "flight.stability",
    "short_period_roots": "flight.stability",
    "roll_subsidence_root": "flight.stability",
    "dutch_roll_roots": "flight.stability",
    # ground vibration tests
    "estimate_frf": "gvt.frf_estimate",
    "EstimatedFrf": "gvt.frf_estimate",
    "FrfEstimator": "gvt.frf_estimate",
    "Window": "gvt.windows",
    "WindowKind": "gvt.windows",
    "ModeSet": "gvt.modeset",
    "mac": "gvt.modeset",
    "extract_modes": "gvt.extraction",
    "ModalMethod": "gvt.extraction",
    "ModalExtraction": "gvt.extraction",
    "StabilisationDiagram": "gvt.stabilisation",
    "plot_stabilisation": "gvt.stabilisation",
    "fe_modes": "gvt.fe_modes",
    "SensorGeometry": "gvt.fe_modes",
    "wing_sensor_geometry": "gvt.fe_modes",
    "simulate_gvt": "gvt.fe_modes",
    "pair_modes": "gvt.pairing",
    "ModePairing": "gvt.pairing",
    "update_model": "gvt.updating",
    "UpdateResult": "gvt.updating",
    # data and files
    "TimeSignals": "core.signals",
    "StateSpaceModel": "core.statespace",
    "StructuralModel": "core.structural",
    "read_signals": "io.data",
    "write_signals_csv": "io.tables",
    "read_model": "io.models",
    "write_model": "io.models",
    "StoredModel": "io.models",
    "read_uff": "io.uff",
    "write_uff": "io.uff",
    "UffData": "io.uff",
    "read_frf": "io.frf_file",
    "write_frf_netcdf": "io.frf_file",
    # errors and warnings
    "FusevibError": "core.exceptions",
    "ValidationError": "core.exceptions",
    "DimensionError": "core.exceptions",
    "ModelError": "core.exceptions",
    "NotFittedError": "core.exceptions",
    "StabilityWarning": "identification.subspace",
    "OrderLimitWarning": "identification.estimator",
    "IdentifiabilityError": "gvt.updating",
}

__all__ = ["__version__", *_HOMES]


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module 'fusevib' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"fusevib.{_HOMES[name]}"), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
