"""Whether prediction-error refinement helps, judged on data the model was not fitted to.

Refinement (:func:`~fusevib.identification.pem.refine`) lowers the error on the data it is
given by construction, so that error cannot say whether it helps: on short or coloured
records it can overfit. As ``SubspaceID`` decides the order, the decision is made on a
held-out part: the last experiment when there are several, else the last
``HOLDOUT_FRACTION`` of the one record. The subspace model with the fitted model's settings
(its order, direct term and horizons) is identified on the rest, refined there, and both are
simulated on the held-out part from their least-squares initial states. The horizons matter:
re-chosen on the shorter part for a given order, they can give a different, even unstable,
model than the one the order was chosen with, and a comparison of two models that fit
nothing decides nothing.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.base import clone
from fusevib.core.exceptions import ModelError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray
from fusevib.identification.estimator import SubspaceID
from fusevib.identification.initial_state import fit_initial_state
from fusevib.identification.metrics import fit_percent
from fusevib.identification.order_selection import HOLDOUT_FRACTION, VALIDATION_TOLERANCE_PERCENT
from fusevib.identification.pem import Criterion, keep_stable, refine
from fusevib.identification.subspace import StabilityWarning


@dataclass(frozen=True)
class RefinementChoice:
    """The held-out comparison behind the decision to refine.

    Attributes
    ----------
    subspace_fit_percent, refined_fit_percent : float
        Mean held-out simulation fit (%) of the subspace model and of its refinement.
    helps : bool
        The refined model fits the held-out part better by more than
        ``VALIDATION_TOLERANCE_PERCENT`` (the margin by which the order choice, too, prefers
        the simpler model): a refinement that leaves the held-out fit where it was is no
        evidence that it helps.
    """

    subspace_fit_percent: float
    refined_fit_percent: float
    helps: bool


def _held_out_fit(model: StateSpaceModel, u: FloatArray, y: FloatArray) -> float:
    try:
        with np.errstate(all="ignore"):
            _, y_hat = fit_initial_state(model, u, y)
    except (ModelError, np.linalg.LinAlgError):  # overflowed: an unstable model fits nothing
        return -np.inf
    fit = float(np.mean(fit_percent(y, y_hat)))
    return fit if np.isfinite(fit) else -np.inf


def refinement_helps(
    fitted: SubspaceID,
    us: Sequence[FloatArray],
    ys: Sequence[FloatArray],
    *,
    dt: float,
    criterion: Criterion,
) -> RefinementChoice:
    """Decide on a held-out part whether refining ``fitted``'s model improves it.

    Parameters
    ----------
    fitted : SubspaceID
        The estimator fitted to all of ``us, ys`` (its order, direct term and horizons are
        kept).
    us, ys : sequence of ndarray, shapes (n_samples_e, n_inputs) and (n_samples_e, n_outputs)
        The experiments.
    dt : float
        Sample time (s).
    criterion : Criterion
        What the refinement minimises.

    Returns
    -------
    RefinementChoice
    """
    if len(us) > 1:
        train_u, train_y, held_u, held_y = list(us[:-1]), list(ys[:-1]), us[-1], ys[-1]
    else:
        cut = round(us[0].shape[0] * (1.0 - HOLDOUT_FRACTION))
        train_u, train_y = [us[0][:cut]], [ys[0][:cut]]
        held_u, held_y = us[0][cut:], ys[0][cut:]
    estimator = clone(fitted)
    if not isinstance(estimator, SubspaceID):
        raise TypeError(f"fitted: expected a SubspaceID, got {type(fitted).__name__}")
    estimator.set_params(
        order=fitted.order_, feedthrough=fitted.feedthrough_, horizon=fitted.horizon_
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)  # the final model warns, not this
        estimator.fit(train_u if len(train_u) > 1 else train_u[0],
                      train_y if len(train_y) > 1 else train_y[0], dt=dt)  # fmt: skip
    base = estimator.model_
    x0 = estimator.x0_ if len(train_u) > 1 else estimator.x0_[0]
    before = _held_out_fit(base, held_u, held_y)
    try:
        refined = refine(
            base,
            train_u,
            train_y,
            criterion=criterion,
            x0=x0,
            stable=keep_stable(fitted.model_, criterion, requested=bool(fitted.stable)),
        ).model
    except ModelError:  # a start refinement cannot use (repeated poles, unstable predictor)
        return RefinementChoice(
            subspace_fit_percent=before, refined_fit_percent=-np.inf, helps=False
        )
    after = _held_out_fit(refined, held_u, held_y)
    return RefinementChoice(
        subspace_fit_percent=before,
        refined_fit_percent=after,
        helps=bool(after > before + VALIDATION_TOLERANCE_PERCENT),
    )
