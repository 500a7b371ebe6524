"""File-to-model workflows behind ``fusevib identify``, ``compare`` and ``predict``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from fusevib import __version__
from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray
from fusevib.identification.conversion import modal_parameters
from fusevib.identification.estimator import OrderCriterion, SubspaceID
from fusevib.identification.metrics import Comparison, compare, fit_percent
from fusevib.identification.pem import Criterion, refine
from fusevib.identification.simulation import simulate_model
from fusevib.identification.subspace import SubspaceMethod
from fusevib.io.models import StoredModel


def parse_names(text: str, option: str) -> tuple[str, ...]:
    """Split a comma-separated list of column names (``--input a,b,c``)."""
    names = tuple(part.strip() for part in text.split(","))
    if not text.strip() or any(not name for name in names):
        raise ValidationError(f"{option}: expected comma-separated column names, got {text!r}")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValidationError(f"{option}: repeated column names: {', '.join(repeated)}")
    return names


def columns(signals: TimeSignals, names: Sequence[str], option: str, source: str) -> FloatArray:
    """The named columns of ``signals``, or an error naming the option and the valid columns."""
    missing = [name for name in names if name not in signals.names]
    if missing:
        raise ValidationError(
            f"{option}: unknown column {missing[0]!r} in {source}; "
            f"its columns are: {', '.join(signals.names)}"
        )
    return signals.select(names).values


@dataclass(frozen=True)
class Identified:
    """A stored model and the estimator that made it."""

    stored: StoredModel
    estimator: SubspaceID
    refined: bool


def identify_signals(
    records: Sequence[TimeSignals],
    inputs: Sequence[str],
    outputs: Sequence[str],
    *,
    order: int | None,
    method: SubspaceMethod,
    horizon: int | None = None,
    max_order: int = 20,
    feedthrough: bool = False,
    noise_model: bool = True,
    order_criterion: OrderCriterion = OrderCriterion.SINGULAR_VALUES,
    refine_criterion: Criterion | None = None,
    sources: Sequence[str] = (),
) -> Identified:
    """Identify one model from named columns of one or several records (experiments).

    Every record must have the same sample time; each gets its own initial state.
    """
    overlap = sorted(set(inputs) & set(outputs))
    if overlap:
        raise ValidationError(f"--output: {overlap[0]!r} is also an input")
    names = list(sources) or [f"record {i + 1}" for i in range(len(records))]
    us = [columns(r, inputs, "--input", src) for r, src in zip(records, names, strict=True)]
    ys = [columns(r, outputs, "--output", src) for r, src in zip(records, names, strict=True)]
    dt = records[0].dt
    for record, src in zip(records[1:], names[1:], strict=True):
        if abs(record.dt - dt) > 1e-6 * dt:
            raise ValidationError(
                f"DATA: {src} is sampled every {record.dt:.6g} s, {names[0]} every {dt:.6g} s; "
                "resample one of them first"
            )
    first = records[0]
    estimator = SubspaceID(
        order="auto" if order is None else order,
        method=method,
        horizon=horizon,
        max_order=max_order,
        feedthrough=feedthrough,
        noise_model=noise_model,
        order_criterion=order_criterion,
    ).fit(
        us,
        ys,
        dt=dt,
        input_names=inputs,
        output_names=outputs,
        input_units=tuple(first.units[first.names.index(n)] for n in inputs),
        output_units=tuple(first.units[first.names.index(n)] for n in outputs),
    )
    model, x0 = estimator.model_, estimator.x0_
    provenance: dict[str, Any] = {
        "tool": f"fusevib {__version__}",
        "method": method.value,
        "order": estimator.order_,
        "order_chosen": "given" if order is not None else f"auto ({order_criterion.value})",
        "noise_model": noise_model,
        "horizon": {"past": estimator.horizon_[0], "future": estimator.horizon_[1]},
        "feedthrough": feedthrough,
        "data": names,
        "n_samples": [r.n_samples for r in records],
        "singular_values": [
            float(v) for v in estimator.singular_values_[: 2 * estimator.order_ + 10]
        ],
        "fit_percent_estimation": estimator.fit_percent_,
    }
    if refine_criterion is not None:
        result = refine(model, us, ys, criterion=refine_criterion, x0=x0 if len(us) > 1 else x0[0])
        model, x0 = result.model, result.x0
        provenance["refinement"] = {
            "criterion": refine_criterion.value,
            "cost_before": result.cost_before,
            "cost_after": result.cost_after,
            "evaluations": result.iterations,
            "converged": result.converged,
        }
        y_hat, _ = simulate_model(model, us[0], x0[0])
        provenance["fit_percent_estimation"] = dict(
            zip(outputs, map(float, fit_percent(ys[0], y_hat)), strict=True)
        )
    modes = modal_parameters(model)
    provenance["modal_parameters"] = [
        {"natural_frequency_hz": float(f), "damping_ratio": float(z)}
        for f, z in zip(modes.natural_frequencies_hz, modes.damping_ratios, strict=True)
    ]
    # The estimation records' initial states are not stored: validation data start elsewhere.
    stored = StoredModel(model=model, x0=None, provenance=provenance)
    return Identified(stored=stored, estimator=estimator, refined=refine_criterion is not None)


def _model_data(stored: StoredModel, signals: TimeSignals, source: str) -> tuple[FloatArray, float]:
    model = stored.model
    u = columns(signals, model.input_names, "MODEL inputs", source)
    dt = signals.dt
    if model.dt is None or abs(dt - model.dt) > 1e-6 * model.dt:
        raise ValidationError(
            f"{source}: sample time {dt:.6g} s differs from the model's dt = {model.dt} s"
        )
    return u, dt


def compare_signals(
    stored: StoredModel,
    signals: TimeSignals,
    *,
    estimate_x0: bool = False,
    steps: int | None = None,
    source: str = "DATA",
) -> Comparison:
    """Fit of a stored model on named columns of ``signals``."""
    u, _ = _model_data(stored, signals, source)
    y = columns(signals, stored.model.output_names, "MODEL outputs", source)
    return compare(stored.model, u, y, steps=steps, x0=stored.x0, estimate_x0=estimate_x0)


def predict_signals(
    stored: StoredModel,
    signals: TimeSignals,
    *,
    estimate_x0: bool = False,
    source: str = "DATA",
) -> TimeSignals:
    """Simulated outputs of a stored model for the inputs in ``signals``.

    With ``estimate_x0`` the measured outputs (same names as the model's) must be present.
    """
    u, _ = _model_data(stored, signals, source)
    x0 = stored.x0
    if estimate_x0:
        from fusevib.identification.initial_state import estimate_initial_state

        y = columns(signals, stored.model.output_names, "--estimate-x0 (outputs)", source)
        x0 = estimate_initial_state(stored.model, u, y)
    y_hat, _ = simulate_model(stored.model, u, x0)
    return TimeSignals(
        time=signals.time,
        values=y_hat,
        names=stored.model.output_names,
        units=stored.model.output_units,
    )


__all__ = [
    "Identified",
    "columns",
    "compare_signals",
    "identify_signals",
    "parse_names",
    "predict_signals",
]
