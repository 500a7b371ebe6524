"""Identification of measured records (DaISy) with default settings, against SIPPY's floors.

Protocol (I. Markovsky, *Control Engineering Practice* 21, 2013, as the workplace README
``../shared/data/real/README.md`` states it): the first 70 % of the samples identify and the
rest validate; both parts are centred with the identification part's means; the validation
record's initial state is estimated by least squares; the fit is
``100 (1 - ||y - yhat|| / ||y - mean(y)||)`` per output, then the mean over outputs.

Floors: the best validation fit SIPPY 1.0.1's N4SID (``SS_D_required=True``) reached over
orders 1-12 under that protocol, measured and published in the same README. A default
``SubspaceID()`` must not score below them.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel
from fusevib.identification import SubspaceID
from fusevib.identification.initial_state import estimate_initial_state
from fusevib.identification.pem import Criterion, refine
from fusevib.identification.simulation import discrete_response
from fusevib.identification.subspace import StabilityWarning
from fusevib.identification.workflow import identify_signals

DATA = Path(__file__).resolve().parent.parent / "data" / "daisy"

#: (file, input columns, output columns, SIPPY N4SID floor %), from the README above.
RECORDS = {
    "dryer": ("dryer.dat", [0], [1], 86.7),
    "exchanger": ("exchanger.dat", [1], [2], 58.4),
    "cd_player_arm": ("CD_player_arm.dat", [0, 1], [2, 3], 74.0),
}


def protocol_fit(name: str) -> tuple[float, SubspaceID]:
    file, inputs, outputs, _ = RECORDS[name]
    table = np.loadtxt(DATA / file)
    u, y = table[:, inputs], table[:, outputs]
    n_id = int(0.7 * table.shape[0])
    u = u - u[:n_id].mean(axis=0)
    y = y - y[:n_id].mean(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        est = SubspaceID().fit(u[:n_id], y[:n_id], dt=1.0)
    uv, yv = u[n_id:], y[n_id:]
    x0 = estimate_initial_state(est.model_, uv, yv)
    y_hat, _ = discrete_response(est.model_, uv, x0)
    error = np.linalg.norm(yv - y_hat, axis=0)
    spread = np.linalg.norm(yv - yv.mean(axis=0), axis=0)
    return float(np.mean(100.0 * (1.0 - error / spread))), est


@pytest.mark.parametrize("name", sorted(RECORDS))
def test_default_identification_meets_the_sippy_floor(name: str) -> None:
    fit, est = protocol_fit(name)
    assert fit >= RECORDS[name][3], (name, fit, est.selection_)


def test_the_choice_is_recorded_with_its_reasons() -> None:
    _, est = protocol_fit("exchanger")
    chosen = est.selection_
    assert chosen["order"]["how"] == "validation"
    assert chosen["order"]["value"] == est.order_
    fits = chosen["feedthrough"]["held_out_fit_percent"]
    # The exchanger needs a direct term (slow sampling of a fast process): D is chosen
    # because its held-out fit is higher.
    assert chosen["feedthrough"]["value"] is True
    assert fits["true"] > fits["false"]
    assert chosen["factorisation"] in ("gram-cholesky", "blocked-qr")


def test_refining_a_model_that_grows_over_the_record_stops_at_its_last_finite_step() -> None:
    # The dryer's order-10 subspace model has a pole at |z| = 1.3; refined with stable=True,
    # Levenberg-Marquardt's steps drive a pair's modulus to 0, where the derivative of
    # r = exp(-exp(s)) was computed as inf * 0: it crashed in the Cholesky factorisation with
    # "array must not contain infs or NaNs". Now it ends lower in cost and strictly stable.
    file, inputs, outputs, _ = RECORDS["dryer"]
    table = np.loadtxt(DATA / file)
    n_id = int(0.7 * table.shape[0])
    u, y = table[:n_id, inputs], table[:n_id, outputs]
    u, y = u - u.mean(axis=0), y - y.mean(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        est = SubspaceID(order=10).fit(u, y, dt=1.0)
    assert np.max(np.abs(np.linalg.eigvals(est.model_.A))) > 1.0
    result = refine(est.model_, u, y, x0=est.x0_[0])
    assert np.isfinite(result.cost_after)
    assert result.cost_after < result.cost_before
    assert np.max(np.abs(np.linalg.eigvals(result.model.A))) < 1.0


def test_the_default_pipeline_refines_the_dryer_and_keeps_it_stable() -> None:
    # What ``fusevib identify --order auto`` runs. The held-out part says refinement helps;
    # the start is stable, so simulation-error refinement keeps every pole inside the circle
    # (free, they move out of it as it runs on, following slow drift), and the refined model
    # validates better than the subspace model it started from.
    file, inputs, outputs, _ = RECORDS["dryer"]
    table = np.loadtxt(DATA / file)
    n_id = int(0.7 * table.shape[0])
    z = table - table[:n_id].mean(axis=0)
    names = [f"c{k}" for k in range(table.shape[1])]
    record = TimeSignals(np.arange(n_id, dtype=float), z[:n_id], tuple(names))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        result = identify_signals(
            [record],
            [names[k] for k in inputs],
            [names[k] for k in outputs],
            refine_criterion=Criterion.SIMULATION,
            refine_if_it_helps=True,
        )
    assert result.refined
    provenance = result.stored.provenance
    assert provenance["refinement"]["stable"] is True
    refined = result.stored.model
    assert np.max(np.abs(refined.poles())) < 1.0
    uv, yv = z[n_id:, inputs], z[n_id:, outputs]

    def validation(model: StateSpaceModel) -> float:
        y_hat, _ = discrete_response(model, uv, estimate_initial_state(model, uv, yv))
        return float(100.0 * (1.0 - np.linalg.norm(yv - y_hat) / np.linalg.norm(yv - yv.mean())))

    assert validation(refined) > validation(result.estimator.model_) + 1.0
