"""How ``SubspaceID(order="auto")`` chooses the order and the direct term: on held-out data.

The model of each candidate order is identified on a training part of the data and simulated
on the rest (:func:`held_out_split`: the last experiment, or the last ``HOLDOUT_FRACTION`` of
one record) from its least-squares initial state; the smallest order within
``VALIDATION_TOLERANCE_PERCENT`` of the best held-out fit is chosen (:func:`held_out_choices`).
The same comparison decides whether ``D`` is estimated, and, in
:mod:`fusevib.identification.refine_choice`, whether refinement helps.
"""

from __future__ import annotations

import enum
import math
import warnings
from collections.abc import Callable

import numpy as np

from fusevib.core.exceptions import ModelError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray
from fusevib.identification.experiments import Experiments
from fusevib.identification.initial_state import fit_initial_state
from fusevib.identification.metrics import fit_percent
from fusevib.identification.projection import Projection
from fusevib.identification.subspace import (
    StabilityWarning,
    order_from_singular_values,
    realise_each,
)


class OrderCriterion(enum.Enum):
    """How ``order="auto"`` picks the model order."""

    #: Canonical correlations above the noise floor (fast; one realisation).
    SINGULAR_VALUES = "singular-values"
    #: The smallest order whose simulation fit on held-out data is within
    #: ``VALIDATION_TOLERANCE_PERCENT`` of the best order's. Every order up to
    #: ``EXHAUSTIVE_ORDERS`` is tried, then a grid up to ``max_order``, refined between the last
    #: grid orders below and at the first one within tolerance (one realisation per order).
    VALIDATION = "validation"


#: Fit (percentage points) an order may lose against the best one and still be preferred for
#: being smaller, under ``OrderCriterion.VALIDATION``.
VALIDATION_TOLERANCE_PERCENT = 0.5
#: Share of a single record held out for ``OrderCriterion.VALIDATION``.
HOLDOUT_FRACTION = 0.25
#: Orders tried one by one under ``OrderCriterion.VALIDATION``; above, a grid growing by 25 %.
EXHAUSTIVE_ORDERS = 12


def order_grid(largest: int) -> list[int]:
    """Every order to ``EXHAUSTIVE_ORDERS``, then steps growing by a quarter, ending at ``largest``."""
    grid = list(range(1, min(largest, EXHAUSTIVE_ORDERS) + 1))
    while grid[-1] < largest:
        grid.append(min(largest, max(grid[-1] + 1, round(grid[-1] * 1.25))))
    return grid


def held_out_split(data: Experiments) -> tuple[Experiments, FloatArray, FloatArray]:
    """Training part and held-out record (the last experiment, or the last quarter of one)."""
    if data.n_experiments > 1:
        return data.part(slice(None, -1)), data.u[-1], data.y[-1]
    n = data.n_samples[0]
    cut = round(n * (1.0 - HOLDOUT_FRACTION))
    return data.part(slice(None), slice(None, cut)), data.u[0][cut:], data.y[0][cut:]


def held_out_choices(
    split: tuple[Experiments, FloatArray, FloatArray],
    project_choice: Callable[[bool], Projection],
    *,
    largest: int,
    order: int | None,
    criterion: OrderCriterion,
    choices: tuple[bool, ...],
    stable: bool,
) -> dict[bool, tuple[int, dict[int, float]]]:
    """Return, per direct-term choice, the order to use and the held-out fit of each one tried.

    The model is identified on the training part (:func:`held_out_split`) and simulated on the
    held-out part from its least-squares initial state. A given order is the only one
    tried; an automatic one is the smallest within ``VALIDATION_TOLERANCE_PERCENT`` of
    the best (``OrderCriterion.VALIDATION``) or the singular-value order. Choices whose
    projections agree (the direct term changes only the automatic horizon) share it, and
    each order's ``B``, ``D``, ``x0`` for all of them come from one regression.

    Parameters
    ----------
    split : (Experiments, ndarray, ndarray)
        The training part and the held-out inputs (n_held, n_inputs) and outputs
        (n_held, n_outputs), scaled as the training part (:func:`held_out_split`).
    project_choice : callable
        The training part's projection for a direct-term choice (``True``: ``D`` estimated).
    largest : int
        Largest order to consider.
    order : int or None
        A given order, or ``None`` for an automatic one.
    criterion : OrderCriterion
        How an automatic order is chosen.
    choices : tuple of bool
        The direct-term choices to score.
    stable : bool
        Reflect unstable poles of the candidate models (``SubspaceID``'s ``stable``).

    Returns
    -------
    dict of bool to (int, dict of int to float)
        Per choice, the order to use and the mean held-out fit (%) of each order tried.
    """
    train, held_u, held_y = split
    groups: list[tuple[Projection, tuple[bool, ...]]] = []
    for d in choices:
        projection = project_choice(d)
        for k, (shared, members) in enumerate(groups):
            if (shared.past, shared.future) == (projection.past, projection.future):
                groups[k] = (shared, (*members, d))
                break
        else:
            groups.append((projection, (d,)))
    fits: dict[bool, dict[int, float]] = {d: {} for d in choices}  # the orders tried
    computed: dict[bool, dict[int, float]] = {d: {} for d in choices}  # and those shared

    def evaluate(
        projection: Projection,
        members: tuple[bool, ...],
        candidate: int,
        tried: tuple[bool, ...],
    ) -> None:
        """Held-out fit of order ``candidate``, recorded for the choices in ``tried``."""
        todo = tuple(d for d in members if candidate not in computed[d])
        if todo:
            computed.update(
                {
                    d: computed[d] | {candidate: fit}
                    for d, fit in held_out_fits(projection, candidate, todo).items()
                }
            )
        for d in tried:
            fits[d][candidate] = computed[d][candidate]

    def held_out_fits(
        projection: Projection, candidate: int, todo: tuple[bool, ...]
    ) -> dict[bool, float]:
        found = dict.fromkeys(todo, -math.inf)
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):  # exploratory
                warnings.simplefilter("ignore", StabilityWarning)
                estimates = realise_each(
                    train,
                    projection,
                    candidate,
                    feedthroughs=todo,
                    noise_model=False,
                    estimate_x0=True,
                    stable=stable,
                )
                for d, est in estimates.items():
                    model = StateSpaceModel(est.A, est.B, est.C, est.D, dt=1.0)
                    _, y_hat = fit_initial_state(model, held_u, held_y)
                    fit = float(np.mean(fit_percent(held_y, y_hat)))
                    found[d] = fit if math.isfinite(fit) else -math.inf
        except (ModelError, np.linalg.LinAlgError):  # a candidate that cannot be realised
            pass
        return found

    def smallest_good(d: bool) -> int:
        best = max(fits[d].values())
        return min(k for k, v in fits[d].items() if v >= best - VALIDATION_TOLERANCE_PERCENT)

    result: dict[bool, tuple[int, dict[int, float]]] = {}
    for projection, members in groups:
        capped = max(1, min(largest, projection.max_order))
        if order is not None or criterion is OrderCriterion.SINGULAR_VALUES:
            chosen = order or order_from_singular_values(
                projection.canonical_correlations,
                projection.n_columns,
                projection.past * (train.n_inputs + train.n_outputs),
                capped,
            )
            evaluate(projection, members, chosen, members)
            result.update({d: (chosen, fits[d]) for d in members})
            continue
        grid = order_grid(capped)
        for candidate in grid:
            evaluate(projection, members, candidate, members)
        for d in members:
            # Refine between the grid order below the first good one and that one.
            first = smallest_good(d)
            below = max((k for k in grid if k < first), default=first)
            for candidate in range(below + 1, first):
                evaluate(projection, members, candidate, (d,))
        result.update({d: (smallest_good(d), dict(sorted(fits[d].items()))) for d in members})
    return result
