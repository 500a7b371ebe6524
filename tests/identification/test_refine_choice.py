"""The held-out decision to refine starts from the model the order was chosen with."""

from __future__ import annotations

import warnings

import numpy as np

from fusevib.identification import SubspaceID
from fusevib.identification.order_selection import VALIDATION_TOLERANCE_PERCENT
from fusevib.identification.pem import Criterion
from fusevib.identification.refine_choice import refinement_helps
from fusevib.identification.subspace import StabilityWarning
from tests.identification.test_real_data import DATA


def test_the_comparison_is_between_models_that_fit_the_held_out_part() -> None:
    """The dryer (DaISy): order 12 is chosen with an automatic horizon.

    Re-identified on the training part with the order fixed, the horizons used to be re-chosen
    (15/15 instead of 12/21) and gave an unstable model whose held-out "fit" was -5e7 %, so
    the decision compared two models that fit nothing. With the fitted horizons kept, the
    subspace model's held-out fit is of the order of the held-out fits the order was chosen
    from.
    """
    table = np.loadtxt(DATA / "dryer.dat")
    n_id = int(0.7 * table.shape[0])
    u, y = table[:n_id, [0]], table[:n_id, [1]]
    u, y = u - u.mean(axis=0), y - y.mean(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        est = SubspaceID().fit(u, y, dt=1.0)
        choice = refinement_helps(est, [u], [y], dt=1.0, criterion=Criterion.SIMULATION)
    assert est.validation_fit_percent_ is not None
    chosen_with = est.validation_fit_percent_[est.order_]
    assert choice.subspace_fit_percent > 0.9 * chosen_with, (choice, chosen_with)
    assert np.isfinite(choice.refined_fit_percent)


def test_a_refinement_that_leaves_the_held_out_fit_unchanged_is_not_taken() -> None:
    """The exchanger (DaISy): refined on the training part, the model moves by nothing.

    Its held-out fit changes by about 1e-10 points. That is no evidence that refinement helps
    (on the validation part refinement of the whole record loses 4.6 points), so the choice
    needs more than ``VALIDATION_TOLERANCE_PERCENT``.
    """
    table = np.loadtxt(DATA / "exchanger.dat")
    n_id = int(0.7 * table.shape[0])
    u, y = table[:n_id, [1]], table[:n_id, [2]]
    u, y = u - u.mean(axis=0), y - y.mean(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        est = SubspaceID().fit(u, y, dt=1.0)
        choice = refinement_helps(est, [u], [y], dt=1.0, criterion=Criterion.SIMULATION)
    assert (
        abs(choice.refined_fit_percent - choice.subspace_fit_percent) < VALIDATION_TOLERANCE_PERCENT
    )
    assert not choice.helps
