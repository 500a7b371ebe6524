"""``SubspaceID``: the subspace identification engine behind a scikit-learn-style estimator.

Examples
--------
>>> est = SubspaceID(order="auto", method=SubspaceMethod.MOESP).fit(u, y, dt=1e-3)  # doctest: +SKIP
>>> est.model_.poles(), est.singular_values_                                        # doctest: +SKIP
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np

from fusevib.core.base import BaseEstimator, check_is_fitted
from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_count, as_enum, as_scalar
from fusevib.identification.experiments import Experiments, as_experiments
from fusevib.identification.hankel import GramBank
from fusevib.identification.metrics import fit_percent
from fusevib.identification.order_selection import (
    OrderCriterion as OrderCriterion,
)
from fusevib.identification.order_selection import held_out_choices, held_out_split
from fusevib.identification.projection import Projection, gram_bank, project
from fusevib.identification.simulation import chunked_outputs, discrete_response
from fusevib.identification.subspace import (
    StabilityWarning,
    SubspaceEstimate,
    SubspaceMethod,
    order_from_singular_values,
    realise,
)


class OrderLimitWarning(UserWarning):
    """``order="auto"`` chose the largest order it was allowed: the true order may be higher."""


class SubspaceID(BaseEstimator):
    """Subspace identification of a discrete-time innovation-form state-space model.

    Parameters
    ----------
    order : int or "auto", default "auto"
        Model order, or chosen automatically (see ``order_criterion``).
    method : SubspaceMethod or str, default MOESP
        ``moesp`` (PO-MOESP), ``n4sid`` or ``cva`` weighting.
    horizon : int, (int, int) or None, default None
        Past and future horizons in samples (block rows); one int sets both. ``None`` picks
        them from the ARX model with the smallest AIC.
    max_order : int, default 20
        Largest order ``order="auto"`` considers.
    feedthrough : bool or "auto", default "auto"
        Estimate ``D`` (a direct input-to-output term). Structural displacement outputs under
        force inputs have none; accelerations and thermal or chemical processes sampled
        slowly do. ``"auto"`` decides on a held-out part of the data (``HOLDOUT_FRACTION`` of
        one record, or the last experiment): the choice with the better held-out fit.
    noise_model : bool, default True
        Estimate the innovation gain ``K`` (needed for k-step prediction).
    estimate_x0 : bool, default True
        Estimate each training experiment's initial state (stored in ``x0_``).
    stable : bool, default False
        Reflect any unstable identified pole into the unit circle (with a
        ``StabilityWarning``). By default the poles are kept as identified, so that
        integrators, rigid-body modes and open-loop-unstable plants are faithful; a model
        with poles outside the unit circle then raises a ``StabilityWarning`` naming them.
    order_criterion : OrderCriterion or str, default VALIDATION
        Rule for ``order="auto"``: the held-out simulation fit (the better model), or the
        canonical correlations above the noise floor (faster, one realisation).

    Attributes
    ----------
    model_ : StateSpaceModel
        Identified model in the data's units (inputs, outputs, ``dt``).
    order_ : int
    horizon_ : tuple of int
        (past, future).
    singular_values_ : ndarray
        Singular values of the weighted projection; plot them to judge the order.
    canonical_correlations_ : ndarray
        CVA canonical correlations (0..1) between future outputs and the past.
    arx_aic_ : ndarray or None
        AIC of ARX orders 1.. when the horizon was chosen automatically.
    x0_ : list of ndarray
        Initial state of each training experiment.
    fit_percent_ : dict of str to float
        Simulation fit (%) on the training data (first experiment), with ``x0_``.
    validation_fit_percent_ : dict of int to float or None
        Mean held-out fit per candidate order, under ``OrderCriterion.VALIDATION`` (for the
        chosen ``feedthrough_``).
    feedthrough_ : bool
        Whether ``D`` was estimated (the held-out decision when ``feedthrough="auto"``).
    selection_ : dict
        What was chosen and why, for a model's provenance: ``order`` and ``feedthrough``
        (each with how it was decided and the held-out fits), ``factorisation`` (the LQ path,
        :class:`~fusevib.identification.lq.Factorisation`) and the numerical ranks of the
        future and past inputs.
    """

    def __init__(
        self,
        *,
        order: int | Literal["auto"] = "auto",
        method: SubspaceMethod | str = SubspaceMethod.MOESP,
        horizon: int | tuple[int, int] | None = None,
        max_order: int = 20,
        feedthrough: bool | Literal["auto"] = "auto",
        noise_model: bool = True,
        estimate_x0: bool = True,
        stable: bool = False,
        order_criterion: OrderCriterion | str = OrderCriterion.VALIDATION,
    ) -> None:
        self.order = order
        self.method = method
        self.horizon = horizon
        self.max_order = max_order
        self.feedthrough = feedthrough
        self.noise_model = noise_model
        self.estimate_x0 = estimate_x0
        self.stable = stable
        self.order_criterion = order_criterion

    def _checked(
        self,
    ) -> tuple[int | None, SubspaceMethod, int | None, int | None, int, OrderCriterion]:
        order = None if self.order == "auto" else as_count(self.order, "order", minimum=1)
        method = as_enum(self.method, SubspaceMethod, "method")
        criterion = as_enum(self.order_criterion, OrderCriterion, "order_criterion")
        max_order = as_count(self.max_order, "max_order", minimum=1)
        if self.horizon is None:
            past = future = None
        elif isinstance(self.horizon, tuple | list):
            if len(self.horizon) != 2:
                raise ValidationError(
                    f"horizon: expected an int or (past, future), got {self.horizon!r}"
                )
            past = as_count(self.horizon[0], "horizon (past)", minimum=1)
            future = as_count(self.horizon[1], "horizon (future)", minimum=1)
        else:
            past = future = as_count(self.horizon, "horizon", minimum=1)
        if not (self.feedthrough == "auto" or isinstance(self.feedthrough, bool | np.bool_)):
            raise ValidationError(
                f"feedthrough: expected True, False or 'auto', got {self.feedthrough!r}"
            )
        for flag in ("noise_model", "estimate_x0", "stable"):
            if not isinstance(getattr(self, flag), bool | np.bool_):
                raise ValidationError(
                    f"{flag}: expected True or False, got {getattr(self, flag)!r}"
                )
        return order, method, past, future, (order or max_order), criterion

    # --------------------------------------------------------------------- fit
    def fit(
        self,
        u: ArrayInput | Sequence[ArrayInput],
        y: ArrayInput | Sequence[ArrayInput],
        *,
        dt: float,
        input_names: Sequence[str] = (),
        output_names: Sequence[str] = (),
        input_units: Sequence[str] = (),
        output_units: Sequence[str] = (),
    ) -> SubspaceID:
        """Identify a model from one experiment or several.

        Parameters
        ----------
        u : array_like (n_samples, n_inputs), or a list of them (one per experiment)
            Inputs.
        y : array_like (n_samples, n_outputs), or a list of them
            Outputs.
        dt : float
            Sample time (s).
        input_names, output_names, input_units, output_units : sequence of str, optional
            Carried into ``model_``.

        Returns
        -------
        self
        """
        order, method, past, future, largest, criterion = self._checked()
        step = as_scalar(dt, "dt", positive=True, unit="s")
        data = as_experiments(u, y, input_names=input_names, output_names=output_names)
        automatic = order is None
        if automatic and future is not None:  # the horizon bounds the orders to try
            largest = max(1, min(largest, future * data.n_outputs - 1))
        choices = (False, True) if self.feedthrough == "auto" else (bool(self.feedthrough),)
        validation: dict[int, float] | None = None
        held_out: dict[bool, float] = {}
        if len(choices) > 1 or (automatic and criterion is OrderCriterion.VALIDATION):
            split = held_out_split(data)  # one training part and one pass over it for every choice
            train_bank = gram_bank(split[0], past, future)

            def project_choice(d: bool) -> Projection:
                return self._project(split[0], method, past, future, largest, d, train_bank)

            per_choice = held_out_choices(
                split,
                project_choice,
                largest=largest,
                order=order,
                criterion=criterion,
                choices=choices,
                stable=self.stable,
            )
            bank = GramBank.grown(train_bank, [data.scaled_z(e) for e in range(data.n_experiments)])
            del train_bank
            held_out = {d: fits[chosen] for d, (chosen, fits) in per_choice.items()}
            feedthrough = max(choices, key=lambda d: (held_out[d], not d))  # ties: no D
            if automatic and criterion is OrderCriterion.VALIDATION:
                order, validation = per_choice[feedthrough]
        else:
            feedthrough, bank = choices[0], None
        self.feedthrough_ = feedthrough
        projection = self._project(data, method, past, future, largest, bank=bank)
        del bank
        if automatic:
            largest = max(1, min(largest, projection.max_order))
        if order is None:
            order = order_from_singular_values(
                projection.canonical_correlations,
                projection.n_columns,
                projection.past * (data.n_inputs + data.n_outputs),
                largest,
            )
        estimate = self._realise(data, projection, order)
        if automatic and estimate.order >= largest:
            limit = (
                f"max_order = {largest}"
                if largest == self.max_order
                else f"{largest}, the most the horizon's {projection.future} future rows allow"
            )
            warnings.warn(
                f"order: the automatic order reached its limit ({limit}); the data may hold "
                "more states than that: raise max_order (or the horizon) to let it choose",
                OrderLimitWarning,
                stacklevel=2,
            )
        self.model_ = _physical_model(
            estimate, data, step, input_names, output_names, input_units, output_units
        )
        self.order_ = estimate.order
        self.horizon_ = (estimate.past, estimate.future)
        self.singular_values_ = estimate.singular_values
        self.canonical_correlations_ = estimate.canonical_correlations
        self.arx_aic_ = estimate.arx_aic
        self.x0_ = estimate.x0
        self.validation_fit_percent_ = validation
        self.method_ = method
        order_choice: dict[str, Any] = {
            "value": estimate.order,
            "how": "given" if not automatic else criterion.value,
        }
        if validation is not None:
            order_choice["held_out_fit_percent"] = {str(k): v for k, v in validation.items()}
        self.selection_: dict[str, Any] = {
            "order": order_choice,
            "feedthrough": {
                "value": feedthrough,
                "how": "held-out fit" if len(choices) > 1 else "given",
                "held_out_fit_percent": {str(d).lower(): v for d, v in held_out.items()},
            },
            "factorisation": projection.factorisation.value,
            "input_rank": {
                "future": projection.input_rank,
                "past_outside_future": projection.past_input_rank,
                "rows": projection.input_rows,
            },
        }
        _warn_if_unstable(self.model_, self.stable)
        # The fit of each output does not depend on its scale: the scaled model on the scaled
        # data (the same states) gives it without a physical copy of the record.
        scaled = StateSpaceModel(estimate.A, estimate.B, estimate.C, estimate.D, dt=step)
        y_hat = chunked_outputs(scaled, data.u[0], estimate.x0[0])
        self.fit_percent_ = dict(
            zip(self.model_.output_names, map(float, fit_percent(data.y[0], y_hat)), strict=True)
        )
        return self

    def _project(
        self,
        data: Experiments,
        method: SubspaceMethod,
        past: int | None,
        future: int | None,
        largest: int,
        feedthrough: bool | None = None,
        bank: GramBank | None = None,
    ) -> Projection:
        return project(
            data,
            method=method,
            past=past,
            future=future,
            max_order=largest,
            feedthrough=self.feedthrough_ if feedthrough is None else feedthrough,
            given_order=None if self.order == "auto" else largest,
            bank=bank,
        )

    def _realise(self, data: Experiments, projection: Projection, order: int) -> SubspaceEstimate:
        return realise(
            data,
            projection,
            order,
            feedthrough=self.feedthrough_,
            noise_model=self.noise_model,
            estimate_x0=self.estimate_x0,
            stable=self.stable,
        )

    # ----------------------------------------------------------------- use
    def _fitted(self) -> StateSpaceModel:
        check_is_fitted(self, "fit(u, y, dt=...)")
        return self.model_

    def predict(self, u: ArrayInput, *, x0: ArrayInput | None = None) -> FloatArray:
        """Simulate the identified model's outputs for inputs ``u``.

        Parameters
        ----------
        u : array_like, shape (n_samples, n_inputs)
            Inputs, in the data's units.
        x0 : array_like, shape (n_states,), optional
            Initial state; zero by default.

        Returns
        -------
        ndarray, shape (n_samples, n_outputs)
        """
        y_hat, _ = discrete_response(self._fitted(), u, x0)
        return y_hat

    def score(self, u: ArrayInput, y: ArrayInput) -> float:
        """Return the mean simulation fit (%) over the outputs, from zero initial state.

        Parameters
        ----------
        u : array_like, shape (n_samples, n_inputs)
            Inputs.
        y : array_like, shape (n_samples, n_outputs)
            Measured outputs.

        Returns
        -------
        float
            ``100 (1 - ||y - yhat|| / ||y - mean(y)||)``, averaged over the outputs.
        """
        return float(np.mean(fit_percent(y, self.predict(u))))


#: How far outside the unit circle a pole must lie to be called unstable.
UNSTABLE_MARGIN = 1e-4


def _warn_if_unstable(model: StateSpaceModel, reflected: bool) -> None:
    """Warn when a model kept poles outside the unit circle (``stable=False``).

    Poles within ``UNSTABLE_MARGIN`` of the circle are taken for integrators (rigid-body
    modes, the inverse of a high-pass), kept without a warning: over 10,000 samples they
    grow by at most ``e``.
    """
    magnitudes = np.abs(model.poles())
    outside = magnitudes[magnitudes > 1.0 + UNSTABLE_MARGIN]
    if outside.size and not reflected:
        warnings.warn(
            f"the identified model is unstable: {outside.size} pole(s) outside the unit "
            f"circle (largest |z| = {outside.max():.8g}); kept as identified (an integrator "
            "or an open-loop-unstable plant); pass stable=True to reflect them inside",
            StabilityWarning,
            stacklevel=3,
        )


def _physical_model(
    estimate: SubspaceEstimate,
    data: Experiments,
    dt: float,
    input_names: Sequence[str],
    output_names: Sequence[str],
    input_units: Sequence[str],
    output_units: Sequence[str],
) -> StateSpaceModel:
    """Undo the channel scaling: u = su * u~, y = sy * y~, e = sy * e~."""
    su, sy = data.u_scale, data.y_scale
    K = None if estimate.K is None else estimate.K / sy[None, :]
    return StateSpaceModel(
        A=estimate.A,
        B=estimate.B / su[None, :],
        C=estimate.C * sy[:, None],
        D=estimate.D * sy[:, None] / su[None, :],
        K=K,
        dt=dt,
        input_names=tuple(input_names),
        output_names=tuple(output_names),
        input_units=tuple(input_units),
        output_units=tuple(output_units),
    )
