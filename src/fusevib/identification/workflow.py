"""File-to-model workflows behind ``fusevib identify``, ``compare`` and ``predict``.

Records are :class:`~fusevib.core.signals.TimeSignals` read from files; columns are picked by
name. Errors name the Python argument at fault (``input_names: unknown column 'F9' in
a.csv; ...``) and the record's source (its file name).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from fusevib import __version__
from fusevib.core.base import clone
from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray
from fusevib.identification.conversion import modal_parameters
from fusevib.identification.estimator import OrderCriterion, SubspaceID
from fusevib.identification.metrics import Comparison, compare, fit_percent
from fusevib.identification.pem import Criterion, keep_stable, refine
from fusevib.identification.refine_choice import refinement_helps
from fusevib.identification.simulation import discrete_response
from fusevib.identification.subspace import SubspaceMethod
from fusevib.io.models import StoredModel


def columns(signals: TimeSignals, names: Sequence[str], label: str, source: str) -> FloatArray:
    """Return the named columns of ``signals``, or raise an error naming ``label`` and the valid columns.

    Parameters
    ----------
    signals : TimeSignals
        The record.
    names : sequence of str
        Columns to pick, in this order.
    label : str
        What asked for the names, the message's first word (``"input_names"``).
    source : str
        Where the record comes from (its file name), for the message.

    Returns
    -------
    ndarray, shape (n_samples, len(names))
        The columns.
    """
    missing = [name for name in names if name not in signals.names]
    if missing:
        raise ValidationError(
            f"{label}: unknown column {missing[0]!r} in {source}; "
            f"its columns are: {', '.join(signals.names)}"
        )
    idx = [signals.names.index(name) for name in names]
    if idx and idx == list(range(idx[0], idx[0] + len(idx))):  # consecutive: a read-only view
        view: FloatArray = signals.values[:, idx[0] : idx[0] + len(idx)]
        return view
    return signals.select(names).values


@dataclass(frozen=True)
class Identified:
    """A stored model and the estimator that made it."""

    stored: StoredModel
    estimator: SubspaceID
    refined: bool


def identify_signals(
    records: Sequence[TimeSignals],
    input_names: Sequence[str],
    output_names: Sequence[str],
    *,
    estimator: SubspaceID | None = None,
    refine_criterion: Criterion | None = None,
    refine_if_it_helps: bool = False,
    sources: Sequence[str] = (),
) -> Identified:
    """Identify one model from named columns of one or several records (experiments).

    Every record must have the same sample time; each gets its own initial state.

    Parameters
    ----------
    records : sequence of TimeSignals
        The experiments, each with every input and output column.
    input_names, output_names : sequence of str
        Columns of the inputs ``u`` and of the outputs ``y``; no name in both.
    estimator : SubspaceID, optional
        How to identify (cloned, so the one given stays unfitted); ``SubspaceID()`` by default.
    refine_criterion : Criterion, optional
        Refine the subspace model by prediction-error minimisation of this criterion. Its
        poles are kept inside the unit circle when the estimator's ``stable`` asks for it, or
        when the criterion is simulation and the subspace model is stable
        (:func:`~fusevib.identification.pem.keep_stable`).
    refine_if_it_helps : bool, default False
        Refine only if refinement improves the fit on a held-out part of the data
        (:func:`~fusevib.identification.refine_choice.refinement_helps`); the comparison is
        stored in the provenance.
    sources : sequence of str, optional
        Where each record comes from (file names), for messages and the provenance;
        ``record 1``, ``record 2``, ... by default.

    Returns
    -------
    Identified
        The stored model (with its provenance: order, horizons, fits, modal parameters), the
        estimator, and whether it was refined.
    """
    inputs, outputs = tuple(input_names), tuple(output_names)
    overlap = sorted(set(inputs) & set(outputs))
    if overlap:
        raise ValidationError(f"output_names: {overlap[0]!r} is also an input")
    names = list(sources) or [f"record {i + 1}" for i in range(len(records))]
    us = [columns(r, inputs, "input_names", src) for r, src in zip(records, names, strict=True)]
    ys = [columns(r, outputs, "output_names", src) for r, src in zip(records, names, strict=True)]
    dt = records[0].dt
    for record, src in zip(records[1:], names[1:], strict=True):
        if abs(record.dt - dt) > 1e-6 * dt:
            raise ValidationError(
                f"records: {src} is sampled every {record.dt:.6g} s, {names[0]} every "
                f"{dt:.6g} s; resample one of them first"
            )
    first = records[0]
    chosen = SubspaceID() if estimator is None else clone(estimator)
    if not isinstance(chosen, SubspaceID):
        raise ValidationError(f"estimator: expected a SubspaceID, got {type(estimator).__name__}")
    params = chosen.get_params()
    method = SubspaceMethod(params["method"])
    criterion = OrderCriterion(params["order_criterion"])
    fitted = chosen.fit(
        us,
        ys,
        dt=dt,
        input_names=inputs,
        output_names=outputs,
        input_units=tuple(first.units[first.names.index(n)] for n in inputs),
        output_units=tuple(first.units[first.names.index(n)] for n in outputs),
    )
    model, x0 = fitted.model_, fitted.x0_
    provenance: dict[str, Any] = {
        "tool": f"fusevib {__version__}",
        "method": method.value,
        "order": fitted.order_,
        "order_chosen": "given" if params["order"] != "auto" else f"auto ({criterion.value})",
        "noise_model": params["noise_model"],
        "horizon": {"past": fitted.horizon_[0], "future": fitted.horizon_[1]},
        "feedthrough": fitted.feedthrough_,
        "selection": fitted.selection_,
        "data": names,
        "n_samples": [r.n_samples for r in records],
        "singular_values": [float(v) for v in fitted.singular_values_[: 2 * fitted.order_ + 10]],
        "fit_percent_estimation": fitted.fit_percent_,
    }
    if refine_criterion is not None and refine_if_it_helps:
        choice = refinement_helps(fitted, us, ys, dt=dt, criterion=refine_criterion)
        provenance["refinement_choice"] = {
            "how": "held-out fit",
            "held_out_fit_percent": {
                "subspace": choice.subspace_fit_percent,
                "refined": choice.refined_fit_percent,
            },
            "refined": choice.helps,
        }
        if not choice.helps:
            refine_criterion = None
    if refine_criterion is not None:
        result = refine(
            model,
            us,
            ys,
            criterion=refine_criterion,
            x0=x0 if len(us) > 1 else x0[0],
            stable=keep_stable(model, refine_criterion, requested=bool(params["stable"])),
        )
        model, x0 = result.model, result.x0
        provenance["refinement"] = {
            "criterion": refine_criterion.value,
            "cost_before": result.cost_before,
            "cost_after": result.cost_after,
            "evaluations": result.iterations,
            "converged": result.converged,
            "stable": result.stable,
            "solver": result.solver.value,
        }
        y_hat, _ = discrete_response(model, us[0], x0[0])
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
    return Identified(stored=stored, estimator=fitted, refined=refine_criterion is not None)


def _model_data(stored: StoredModel, signals: TimeSignals, source: str) -> tuple[FloatArray, float]:
    model = stored.model
    u = columns(signals, model.input_names, "model inputs", source)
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
    source: str = "signals",
) -> Comparison:
    """Fit of a stored model on named columns of ``signals``.

    Parameters
    ----------
    stored : StoredModel
        The model; its ``x0`` (zero if ``None``) starts the simulation.
    signals : TimeSignals
        A record with the model's input and output columns, at the model's sample time.
    estimate_x0 : bool
        Estimate the initial state on this record instead (least squares).
    steps : int, optional
        ``steps``-ahead prediction instead of simulation (samples).
    source : str
        Where the record comes from (its file name), for messages.

    Returns
    -------
    Comparison
        Fit (%) per output, and the simulated outputs.
    """
    u, _ = _model_data(stored, signals, source)
    y = columns(signals, stored.model.output_names, "model outputs", source)
    return compare(stored.model, u, y, steps=steps, x0=stored.x0, estimate_x0=estimate_x0)


def predict_signals(
    stored: StoredModel,
    signals: TimeSignals,
    *,
    estimate_x0: bool = False,
    source: str = "signals",
) -> TimeSignals:
    """Simulate the outputs of a stored model for the inputs in ``signals``.

    Parameters
    ----------
    stored : StoredModel
        The model; its ``x0`` (zero if ``None``) starts the simulation.
    signals : TimeSignals
        A record with the model's input columns, at the model's sample time.
    estimate_x0 : bool
        Estimate the initial state on this record; its measured outputs (the model's output
        names) must then be present.
    source : str
        Where the record comes from (its file name), for messages.

    Returns
    -------
    TimeSignals
        The simulated outputs on the record's time (s), in the model's output units.
    """
    u, _ = _model_data(stored, signals, source)
    if estimate_x0:  # x0 and the simulation from it, from the same pieces
        from fusevib.identification.initial_state import fit_initial_state

        y = columns(signals, stored.model.output_names, "estimate_x0 (outputs)", source)
        _, y_hat = fit_initial_state(stored.model, u, y)
    else:
        y_hat, _ = discrete_response(stored.model, u, stored.x0)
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
    "predict_signals",
]
