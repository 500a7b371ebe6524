"""``FuselagePredictor``: wing sensors in, fuselage translations and rotations out.

A discrete-time state-space model from the sensor channels (patch voltages, or deflections
rebuilt from them) to the fuselage degrees of freedom, identified with
:class:`~fusevib.identification.estimator.SubspaceID`. With a lead of ``L`` samples the model is
fitted to predict ``y[k + L]`` from the sensors up to ``k`` (to cover an actuator's latency);
the lead costs accuracy, which :meth:`FuselagePredictor.score` reports.

Use it on a batch (:meth:`predict`) or one sample at a time on board (:meth:`step`); both run
the same recursion ``y[k] = C x[k] + D u[k]``, ``x[k+1] = A x[k] + B u[k]`` and agree to rounding.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np

from fusevib import __version__
from fusevib.core.exceptions import NotFittedError, ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_scalar, as_signal_array, as_vector
from fusevib.identification.estimator import OrderCriterion, SubspaceID
from fusevib.identification.experiments import as_records
from fusevib.identification.metrics import fit_percent
from fusevib.identification.simulation import simulate_model
from fusevib.identification.subspace import SubspaceMethod
from fusevib.io.atomic import atomic_write_text
from fusevib.io.models import StoredModel, model_from_dict, model_to_dict

#: The fuselage reference point's translations (m) and rotations (rad).
FUSELAGE_DOFS = ("x", "y", "z", "rx", "ry", "rz")
FUSELAGE_UNITS = ("m", "m", "m", "rad", "rad", "rad")
FORMAT = "fusevib.predictor/1"


class FuselagePredictor:
    """Predict the fuselage's motion from wing sensors.

    Parameters (keyword-only)
    -------------------------
    order : int or "auto", default "auto"
        Model order.
    method : SubspaceMethod or str, default MOESP
    horizon : int, optional
        Subspace horizon (samples); ARX + AIC by default.
    max_order : int, default 30
        Largest order "auto" considers.
    lead_samples : int, default 0
        Predict ``lead_samples`` ahead (``y[k + lead]`` from sensors up to ``k``).
    feedthrough : bool, default True
        Direct sensor-to-output term (sensors and fuselage respond together).
    order_criterion : OrderCriterion or str, default SINGULAR_VALUES
        How ``order="auto"`` chooses (``"validation"``: held-out simulation fit).

    Attributes
    ----------
    model_ : StateSpaceModel
        Sensors -> fuselage model (discrete, ``dt``).
    lead_samples_ : int
    lead_time_s_ : float
    fit_percent_ : dict of str to float
        Fit on the training data.
    """

    def __init__(
        self,
        *,
        order: int | Literal["auto"] = "auto",
        method: SubspaceMethod | str = SubspaceMethod.MOESP,
        horizon: int | None = None,
        max_order: int = 30,
        lead_samples: int = 0,
        feedthrough: bool = True,
        order_criterion: OrderCriterion | str = OrderCriterion.SINGULAR_VALUES,
    ) -> None:
        self.order = order
        self.method = method
        self.horizon = horizon
        self.max_order = max_order
        self.lead_samples = lead_samples
        self.feedthrough = feedthrough
        self.order_criterion = order_criterion

    def get_params(self) -> dict[str, Any]:
        """Constructor parameters."""
        return {
            "order": self.order,
            "method": self.method,
            "horizon": self.horizon,
            "max_order": self.max_order,
            "lead_samples": self.lead_samples,
            "feedthrough": self.feedthrough,
            "order_criterion": self.order_criterion,
        }

    # ------------------------------------------------------------------ fit
    def fit(
        self,
        sensors: ArrayInput | Sequence[ArrayInput],
        fuselage: ArrayInput | Sequence[ArrayInput],
        *,
        dt: float,
        sensor_names: Sequence[str] = (),
        output_names: Sequence[str] = FUSELAGE_DOFS,
        sensor_units: Sequence[str] = (),
        output_units: Sequence[str] | None = None,
    ) -> FuselagePredictor:
        """Identify the sensors -> fuselage model.

        Parameters
        ----------
        sensors : array_like (n_samples, n_sensors), or a list of them (one per load case)
            Sensor signals (V for patch voltages, m for rebuilt deflections).
        fuselage : array_like (n_samples, n_outputs), or a list of them
            Fuselage motion (default outputs x, y, z in m and rx, ry, rz in rad).
        dt : float
            Sample time (s).
        sensor_names, output_names, sensor_units, output_units : sequence of str
            Channel names and units, stored with the model. The default output names and
            units (x, y, z in m; rx, ry, rz in rad) apply to six outputs.

        Returns
        -------
        self
        """
        lead = self.lead_samples
        if isinstance(lead, bool) or not isinstance(lead, int | np.integer) or lead < 0:
            raise ValidationError(f"lead_samples: expected a non-negative integer, got {lead!r}")
        us = [as_signal_array(u, "sensors") for u in as_records(sensors, "sensors")]
        ys = [as_signal_array(y, "fuselage") for y in as_records(fuselage, "fuselage")]
        if len(us) != len(ys):
            raise ValidationError(
                f"fuselage: expected {len(us)} records like sensors, got {len(ys)}"
            )
        for u, y in zip(us, ys, strict=True):
            if u.shape[0] != y.shape[0]:
                raise ValidationError(
                    f"fuselage: expected {u.shape[0]} samples like sensors, got {y.shape[0]}"
                )
            if u.shape[0] <= lead:
                raise ValidationError(f"lead_samples: {lead} is not shorter than the record")
        shifted_u = [u[: u.shape[0] - lead] for u in us]
        shifted_y = [y[lead:] for y in ys]
        step = as_scalar(dt, "dt", positive=True, unit="s")
        n_out = ys[0].shape[1]
        names = tuple(output_names)
        if names == FUSELAGE_DOFS and n_out != len(FUSELAGE_DOFS):  # defaults fit 6 outputs only
            names = ()
        if output_units is None:
            units: tuple[str, ...] = FUSELAGE_UNITS if names == FUSELAGE_DOFS else ()
        else:
            units = tuple(output_units)
        estimator = SubspaceID(
            order=self.order,
            method=self.method,
            horizon=self.horizon,
            max_order=self.max_order,
            feedthrough=self.feedthrough,
            noise_model=False,
            order_criterion=self.order_criterion,
        ).fit(
            shifted_u,
            shifted_y,
            dt=step,
            input_names=sensor_names,
            output_names=names,
            input_units=sensor_units,
            output_units=units,
        )
        self.model_ = estimator.model_
        self.lead_samples_ = int(lead)
        self.lead_time_s_ = lead * step
        self.order_ = estimator.order_
        y_hat, _ = simulate_model(self.model_, shifted_u[0], estimator.x0_[0])
        self.fit_percent_ = dict(
            zip(self.model_.output_names, map(float, fit_percent(shifted_y[0], y_hat)), strict=True)
        )
        self._prepare()
        return self

    def _prepare(self) -> None:
        m = self.model_
        self._system = np.block([[m.A, m.B], [m.C, m.D]])
        self._buffer = np.zeros(m.n_states + m.n_inputs)
        self._n = m.n_states
        self.reset()

    def _fitted(self) -> StateSpaceModel:
        if not hasattr(self, "model_"):
            raise NotFittedError(
                "This FuselagePredictor is not fitted yet; call fit(sensors, fuselage, dt=...) or load()"
            )
        return self.model_

    # -------------------------------------------------------------- use
    def predict(self, sensors: ArrayInput, *, x0: ArrayInput | None = None) -> FloatArray:
        """Predictions for a batch: row ``k`` is the fuselage at ``k + lead`` (n_samples, n_outputs)."""
        y_hat, _ = simulate_model(self._fitted(), sensors, x0)
        return y_hat

    def reset(self, x0: ArrayInput | None = None) -> None:
        """Start streaming from state ``x0`` (zero by default)."""
        model = self._fitted()
        self._state = (
            np.zeros(model.n_states)
            if x0 is None
            else np.array(as_vector(x0, "x0", length=model.n_states))
        )

    def step(self, sample: ArrayInput) -> FloatArray:
        """One sample in (n_sensors,), one prediction out (n_outputs,): for streaming on board."""
        self._fitted()
        buffer = self._buffer
        buffer[: self._n] = self._state
        buffer[self._n :] = sample
        result = self._system @ buffer
        self._state = result[: self._n]
        out: FloatArray = result[self._n :]
        return out

    def score(self, sensors: ArrayInput, fuselage: ArrayInput) -> dict[str, float]:
        """Fit (%) per output of the predictions against the measured fuselage, lead included."""
        model = self._fitted()
        u = as_signal_array(sensors, "sensors", n_channels=model.n_inputs)
        y = as_signal_array(fuselage, "fuselage", n_channels=model.n_outputs)
        lead = self.lead_samples_
        y_hat = self.predict(u[: u.shape[0] - lead])
        fits = fit_percent(y[lead:], y_hat)
        return dict(zip(model.output_names, map(float, fits), strict=True))

    @classmethod
    def from_model(cls, model: StateSpaceModel, *, lead_samples: int = 0) -> FuselagePredictor:
        """Wrap an existing discrete-time sensors -> fuselage model (e.g. identified elsewhere)."""
        if model.dt is None:
            raise ValidationError(
                "model: expected a discrete-time model (dt set), got continuous time"
            )
        predictor = cls(order=model.n_states, lead_samples=lead_samples)
        predictor.model_ = model
        predictor.lead_samples_ = int(lead_samples)
        predictor.lead_time_s_ = lead_samples * model.dt
        predictor.order_ = model.n_states
        predictor.fit_percent_ = {}
        predictor._prepare()
        return predictor

    # -------------------------------------------------------------- files
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: the model (``fusevib.statespace/1``) plus the lead."""
        return {
            "format": FORMAT,
            "tool": f"fusevib {__version__}",
            "lead_samples": self.lead_samples_,
            "lead_time_s": self.lead_time_s_,
            "fit_percent_training": self.fit_percent_,
            "parameters": {
                k: (v.value if hasattr(v, "value") else v) for k, v in self.get_params().items()
            },
            "model": model_to_dict(StoredModel(model=self._fitted())),
        }

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the predictor as JSON, atomically."""
        atomic_write_text(path, json.dumps(self.to_dict(), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> FuselagePredictor:
        """Read a predictor written by :meth:`save`."""
        source = Path(path)
        if not source.is_file():
            raise ValidationError(f"PREDICTOR: file {str(source)!r} does not exist")
        try:
            content = json.loads(source.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ValidationError(f"PREDICTOR: {source.name} is not valid JSON: {exc}") from None
        if not isinstance(content, dict) or content.get("format") != FORMAT:
            raise ValidationError(f"PREDICTOR: {source.name}: expected format {FORMAT!r}")
        params = dict(content.get("parameters", {}))
        predictor = cls(**params)
        stored = model_from_dict(content["model"], f"PREDICTOR: {source.name}")
        predictor.model_ = stored.model
        predictor.lead_samples_ = int(content["lead_samples"])
        predictor.lead_time_s_ = float(content["lead_time_s"])
        predictor.fit_percent_ = dict(content.get("fit_percent_training", {}))
        predictor.order_ = stored.model.n_states
        predictor._prepare()
        return predictor
