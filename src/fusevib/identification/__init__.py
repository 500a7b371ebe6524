"""System identification: subspace state-space models from time or frequency data.

The names below load their modules on first use, so that ``fusevib identify`` starts fast.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from fusevib.identification.conversion import (
        ContinuousMethod,
        ModalParameters,
        modal_parameters,
        to_continuous,
    )
    from fusevib.identification.estimator import OrderCriterion, OrderLimitWarning, SubspaceID
    from fusevib.identification.frequency import FrequencyIdentification, identify_frf
    from fusevib.identification.initial_state import estimate_initial_state
    from fusevib.identification.metrics import Comparison, compare, fit_percent
    from fusevib.identification.pem import Criterion, Refinement, refine
    from fusevib.identification.preprocessing import Trend, detrend, resample
    from fusevib.identification.simulation import predict_model
    from fusevib.identification.subspace import StabilityWarning, SubspaceMethod

_HOMES = {
    "ContinuousMethod": "conversion",
    "ModalParameters": "conversion",
    "modal_parameters": "conversion",
    "to_continuous": "conversion",
    "OrderCriterion": "estimator",
    "OrderLimitWarning": "estimator",
    "SubspaceID": "estimator",
    "FrequencyIdentification": "frequency",
    "identify_frf": "frequency",
    "estimate_initial_state": "initial_state",
    "Comparison": "metrics",
    "compare": "metrics",
    "fit_percent": "metrics",
    "Criterion": "pem",
    "Refinement": "pem",
    "refine": "pem",
    "Trend": "preprocessing",
    "detrend": "preprocessing",
    "resample": "preprocessing",
    "predict_model": "simulation",
    "StabilityWarning": "subspace",
    "SubspaceMethod": "subspace",
}

__all__ = [
    "Comparison",
    "ContinuousMethod",
    "Criterion",
    "FrequencyIdentification",
    "ModalParameters",
    "OrderCriterion",
    "OrderLimitWarning",
    "Refinement",
    "StabilityWarning",
    "SubspaceID",
    "SubspaceMethod",
    "Trend",
    "compare",
    "detrend",
    "estimate_initial_state",
    "fit_percent",
    "identify_frf",
    "modal_parameters",
    "predict_model",
    "refine",
    "resample",
    "to_continuous",
]


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module 'fusevib.identification' has no attribute {name!r}")
    return getattr(importlib.import_module(f"fusevib.identification.{_HOMES[name]}"), name)
