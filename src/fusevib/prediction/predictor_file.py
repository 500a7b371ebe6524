"""A fuselage predictor as a JSON file: ``format: fusevib.predictor/2``.

::

    {"format": "fusevib.predictor/2", "tool": "fusevib 0.2.0",
     "lead_samples": 4, "lead_time_s": 0.02, "fit_percent_training": {"z": 99.1, ...},
     "estimator": {"class": "SubspaceID", "parameters": {"order": "auto", ...}} or null,
     "model": {... fusevib.statespace/1 ...}}

``estimator`` is how the model was identified (null for a predictor wrapped around a model
made elsewhere); ``model`` holds the matrices, the sample time and the channel names and
units. Files of the first format (``fusevib.predictor/1``, whose flat ``parameters`` were
those of the estimator) are read too.
"""

from __future__ import annotations

import enum
import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fusevib import __version__
from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import as_count, as_enum
from fusevib.identification.estimator import OrderCriterion, SubspaceID
from fusevib.identification.subspace import SubspaceMethod
from fusevib.io.atomic import atomic_write_text
from fusevib.io.models import StoredModel, model_from_dict, model_to_dict, read_json

if TYPE_CHECKING:
    from fusevib.prediction.predictor import FuselagePredictor

FORMAT = "fusevib.predictor/2"
FORMAT_V1 = "fusevib.predictor/1"


def _plain(value: Any) -> Any:
    """Convert a parameter value to JSON: enums by value, tuples as lists."""
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


def predictor_to_dict(predictor: FuselagePredictor) -> dict[str, Any]:
    """Return the JSON-ready form of a fitted predictor (see the module docstring).

    Parameters
    ----------
    predictor : FuselagePredictor
        A fitted predictor.

    Returns
    -------
    dict
    """
    model = predictor._fitted()
    estimator = getattr(predictor, "estimator_", None) or predictor.estimator
    return {
        "format": FORMAT,
        "tool": f"fusevib {__version__}",
        "lead_samples": predictor.lead_samples_,
        "lead_time_s": predictor.lead_time_s_,
        "fit_percent_training": predictor.fit_percent_,
        "estimator": None
        if estimator is None
        else {
            "class": type(estimator).__name__,
            "parameters": {k: _plain(v) for k, v in estimator.get_params(deep=False).items()},
        },
        "model": model_to_dict(StoredModel(model=model)),
    }


def save_predictor(predictor: FuselagePredictor, path: str | os.PathLike[str]) -> None:
    """Write ``predictor`` to ``path`` as JSON, atomically.

    Parameters
    ----------
    predictor : FuselagePredictor
        A fitted predictor.
    path : path-like
        The file to write.
    """
    atomic_write_text(path, json.dumps(predictor_to_dict(predictor), indent=1) + "\n")


def _estimator(content: dict[str, Any], where: str) -> SubspaceID | None:
    """Return the estimator stored in a file of either format."""
    if content["format"] == FORMAT_V1:
        params = _mapping(content.get("parameters"), "parameters", where)
        params.pop("lead_samples", None)
        return _subspace(
            {"noise_model": False, "max_order": 30, "feedthrough": True, **params}, where
        )
    stored = content.get("estimator")
    if stored is None:
        return None
    if not isinstance(stored, dict) or stored.get("class") != "SubspaceID":
        raise ValidationError(f"{where}: estimator: expected class 'SubspaceID', got {stored!r}")
    return _subspace(_mapping(stored.get("parameters"), "estimator.parameters", where), where)


def _mapping(value: Any, key: str, where: str) -> dict[str, Any]:
    """Check that a key of the file holds a JSON object (an empty one when absent)."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ValidationError(f"{where}: {key}: expected a JSON object, got {value!r}")
    return dict(value)


def _subspace(params: dict[str, Any], where: str) -> SubspaceID:
    """Build a SubspaceID from stored parameters, tuples and enums restored (they round-trip)."""
    if isinstance(params.get("horizon"), list):
        params["horizon"] = tuple(params["horizon"])
    for name, kind in (("method", SubspaceMethod), ("order_criterion", OrderCriterion)):
        if name in params:
            params[name] = as_enum(params[name], kind, f"{where}: estimator parameters: {name}")
    try:
        return SubspaceID(**params)
    except TypeError as exc:
        raise ValidationError(f"{where}: estimator parameters: {exc}") from None


def load_predictor(path: str | os.PathLike[str]) -> FuselagePredictor:
    """Read a predictor written by :func:`save_predictor` (or in the older format).

    Parameters
    ----------
    path : path-like
        The file to read.

    Returns
    -------
    FuselagePredictor
        Fitted: ready to ``predict``, ``step`` and ``score``.
    """
    from fusevib.prediction.predictor import FuselagePredictor

    source = Path(path)
    where = f"predictor file {source.name}"
    content = read_json(source, kind="predictor file", expected="a fusevib predictor JSON file")
    if not isinstance(content, dict) or content.get("format") not in (FORMAT, FORMAT_V1):
        found = content.get("format") if isinstance(content, dict) else None
        raise ValidationError(f"{where}: expected format {FORMAT!r}, got {found!r}")
    for key in ("model", "lead_samples", "lead_time_s"):
        if key not in content:
            raise ValidationError(f"{where}: missing key {key!r}")
    estimator = _estimator(content, where)
    stored = model_from_dict(content["model"], where)
    lead, lead_time = content["lead_samples"], content["lead_time_s"]
    lead = as_count(lead, f"{where}: lead_samples")
    if (
        isinstance(lead_time, bool)
        or not isinstance(lead_time, int | float)
        or not 0.0 <= lead_time < math.inf
    ):
        raise ValidationError(
            f"{where}: lead_time_s: expected a number >= 0 (s), got {lead_time!r:.60}"
        )
    fits = _mapping(content.get("fit_percent_training"), "fit_percent_training", where)
    for name, fit in fits.items():
        if isinstance(fit, bool) or not isinstance(fit, int | float):
            raise ValidationError(
                f"{where}: fit_percent_training: {name}: expected a number (%), got {fit!r:.60}"
            )
    predictor = FuselagePredictor.from_model(stored.model, lead_samples=lead)
    predictor.estimator = estimator
    predictor.lead_time_s_ = float(lead_time)
    predictor.fit_percent_ = fits
    return predictor
