"""What a worker does with a case: pure, module-level functions of (spec, case).

Dask pickles them by reference, so they hold no state: every flight is rebuilt from the spec
and the case (its seeds from :func:`~fusevib.campaign.cases.case_seeds`), and each returns
small arrays, never the record. A fit-and-score campaign runs :func:`fit_task` once per
group, then :func:`score_task` per case with that group's predictor.

Warnings: the identification's :class:`~fusevib.identification.subspace.StabilityWarning`
(a candidate or the model has a pole on or outside the unit circle, as the charge amplifier's
high-pass puts one at z = 1) and :class:`~fusevib.identification.estimator.OrderLimitWarning`
(an automatic order reached ``max_order``) are expected in a sweep and not raised in a task;
every other warning is.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from fusevib.campaign.cases import Case, case_seeds
from fusevib.campaign.spec import CampaignSpec
from fusevib.core.validation import FloatArray
from fusevib.identification.estimator import OrderLimitWarning, SubspaceID
from fusevib.loads.disturbance import Turbulence
from fusevib.prediction.predictor import FuselagePredictor
from fusevib.scenario.flight import Flight
from fusevib.scenario.record import FlightRecord
from fusevib.structure.aircraft import PointMass

#: A DOF whose RMS over a record is below this (m or rad) did not move; no fit is claimed
#: (vertical gusts leave x, y and rz of the symmetric aircraft below 1e-8, as in Chapter 5).
MOVED_RMS = 1e-9


@dataclass(frozen=True)
class CaseResult:
    """The results of one case (what the store keeps).

    Attributes
    ----------
    index : tuple of int
        The case's position along every axis.
    fit_percent : ndarray, shape (n_dof,)
        NRMSE fit (%) of the predicted fuselage DOFs; NaN for a DOF that did not move, for a
        training case, and for fly-only campaigns.
    rms : ndarray, shape (n_dof,)
        RMS of each fuselage DOF over the record (m or rad).
    sensor_rms_v : float
        RMS of the recorded patch voltages, all channels and samples (V).
    order : float
        The predictor's order (NaN when there is none).
    """

    index: tuple[int, ...]
    fit_percent: FloatArray
    rms: FloatArray
    sensor_rms_v: float
    order: float


def build_flight(spec: CampaignSpec, case: Case) -> Flight:
    """Build the :class:`~fusevib.scenario.flight.Flight` of a case: aircraft, payload, layout, condition.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    case : Case
        The case.

    Returns
    -------
    Flight
    """
    aircraft = spec.aircraft
    payload = float(case.value("payload_kg"))
    if payload > 0.0:
        mass = PointMass("campaign payload", payload, spec.payload_position_m)
        aircraft = replace(aircraft, point_masses=(*aircraft.point_masses, mass))
    label = case.value("layout")
    layout = next(c for c in spec.sweep.layout if c.label == label).patch_layout()
    return Flight(
        aircraft,
        layout=layout,
        chain=spec.chain,
        airspeed_m_s=float(case.value("airspeed_m_s")),
        altitude_m=float(case.value("altitude_m")),
        n_modes=spec.n_modes,
    )


def fly_case(spec: CampaignSpec, case: Case) -> FlightRecord:
    """Fly a case through its turbulence, with its own seeds.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    case : Case
        The case.

    Returns
    -------
    FlightRecord
    """
    seed, noise_seed = case_seeds(spec.seed, case)
    turbulence = Turbulence(case.value("severity"), model=spec.turbulence)
    return build_flight(spec, case).fly(
        turbulence, duration_s=spec.duration_s, dt=spec.dt_s, seed=seed, noise_seed=noise_seed
    )


def _rms(record: FlightRecord, spec: CampaignSpec) -> tuple[FloatArray, float]:
    fuselage = record.fuselage.select(list(spec.dofs)).values
    rms = np.sqrt(np.mean(fuselage**2, axis=0))
    return rms, float(np.sqrt(np.mean(record.sensors.values**2)))


def fly_task(spec: CampaignSpec, case: Case) -> CaseResult:
    """Fly only: the RMS of each DOF and of the sensors.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    case : Case
        The case.

    Returns
    -------
    CaseResult
        ``fit_percent`` and ``order`` NaN.
    """
    rms, sensor_rms = _rms(fly_case(spec, case), spec)
    nan = np.full(len(spec.dofs), np.nan)
    return CaseResult(case.index, nan, rms, sensor_rms, math.nan)


@dataclass(frozen=True)
class FitResult:
    """A group's fitted predictor and its training cases' entries.

    Attributes
    ----------
    predictor : FuselagePredictor
        Fitted on the group's training records together.
    train : tuple of CaseResult
        One per training case: ``fit_percent`` NaN (no fit is claimed on the records it was
        fitted on), the RMS values and the predictor's order.
    """

    predictor: FuselagePredictor
    train: tuple[CaseResult, ...]


def fit_task(spec: CampaignSpec, train: tuple[Case, ...]) -> FitResult:
    """Fly a group's training cases and fit one predictor on all of them.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    train : tuple of Case
        The group's training cases (same layout, order and lead).

    Returns
    -------
    FitResult
    """
    from fusevib.identification.subspace import StabilityWarning

    first = train[0]
    order = int(first.value("order"))
    estimator = SubspaceID(
        order="auto" if order == 0 else order,
        max_order=spec.predictor.max_order,
        horizon=spec.predictor.horizon,
        feedthrough=True,
        noise_model=False,
        stable=spec.predictor.stable,
    )
    records = [fly_case(spec, case) for case in train]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        warnings.simplefilter("ignore", OrderLimitWarning)
        predictor = FuselagePredictor(
            estimator=estimator, lead_samples=int(first.value("lead_samples"))
        ).fit(
            [r.sensors for r in records],
            [r.fuselage.select(list(spec.dofs)) for r in records],
        )
    nan = np.full(len(spec.dofs), np.nan)
    entries = []
    for case, record in zip(train, records, strict=True):
        rms, sensor_rms = _rms(record, spec)
        entries.append(CaseResult(case.index, nan.copy(), rms, sensor_rms, float(predictor.order_)))
    return FitResult(predictor, tuple(entries))


def score_task(
    spec: CampaignSpec, case: Case, predictor: FuselagePredictor | FitResult
) -> CaseResult:
    """Fly a case and score a predictor on it.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    case : Case
        The case.
    predictor : FuselagePredictor or FitResult
        Fitted, with the campaign's outputs (or the fit task's result that holds it).

    Returns
    -------
    CaseResult
        ``fit_percent`` NaN for the DOFs that did not move (RMS below :data:`MOVED_RMS`).
    """
    if isinstance(predictor, FitResult):
        predictor = predictor.predictor
    record = fly_case(spec, case)
    rms, sensor_rms = _rms(record, spec)
    scores = predictor.score_outputs(record.sensors, record.fuselage)
    fits = np.array([scores[d] for d in spec.dofs])
    fits[rms < MOVED_RMS] = np.nan
    return CaseResult(case.index, fits, rms, sensor_rms, float(predictor.order_))
