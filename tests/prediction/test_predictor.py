"""FuselagePredictor on the thesis 3-DOF chain: wing displacements in, fuselage out."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from fusevib.core.exceptions import NotFittedError, ValidationError
from fusevib.identification.subspace import StabilityWarning
from fusevib.prediction import FuselagePredictor

from ..identification.conftest import DT_3DOF_S, noisy, three_dof


@pytest.fixture(scope="module")
def records() -> tuple[np.ndarray, ...]:
    """Random wing forces drive the chain; sensors see x1, x3 (40 dB noise), the truth is x2."""
    rng = np.random.default_rng(42)
    system = three_dof(outputs=(0, 1, 2))
    out = []
    for _ in range(2):
        x = system.simulate(rng.standard_normal((20000, 2)))
        out += [noisy(x[:, [0, 2]], 40, rng), x[:, [1]]]
    return tuple(out)


@pytest.fixture(scope="module")
def fitted(records: tuple[np.ndarray, ...]) -> FuselagePredictor:
    sensors, fuselage, _, _ = records
    return FuselagePredictor().fit(
        sensors,
        fuselage,
        dt=DT_3DOF_S,
        sensor_names=["x1", "x3"],
        output_names=["z"],
        output_units=["m"],
    )


def test_predicts_the_fuselage_on_a_new_realisation(
    fitted: FuselagePredictor, records: tuple[np.ndarray, ...]
) -> None:
    _, _, sensors, fuselage = records
    assert fitted.score(sensors, fuselage)["z"] > 98.0


def test_streaming_equals_batch(fitted: FuselagePredictor, records: tuple[np.ndarray, ...]) -> None:
    _, _, sensors, _ = records
    batch = fitted.predict(sensors[:3000])
    fitted.reset()
    stream = np.array([fitted.step(sample).copy() for sample in sensors[:3000]])
    assert np.allclose(stream, batch, rtol=0, atol=1e-10 * np.abs(batch).max())


def test_lead_time_costs_accuracy(records: tuple[np.ndarray, ...]) -> None:
    sensors, fuselage, sensors_val, fuselage_val = records
    # The disturbance is white, so the future is partly unknowable: the fit must fall with the
    # lead (measured: 99.5 % at 0, 98.6 % at 10 ms, 65 % at 20 ms). A lead makes the target
    # non-causal; the subspace step may reflect a spurious pole (StabilityWarning, not examined).
    fits = {}
    for lead in (0, 10, 20):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StabilityWarning)
            predictor = FuselagePredictor(lead_samples=lead).fit(sensors, fuselage, dt=DT_3DOF_S)
        assert predictor.lead_time_s_ == pytest.approx(lead * DT_3DOF_S)
        fits[lead] = predictor.score(sensors_val, fuselage_val)["y1"]
    assert fits[0] > fits[10] > fits[20]
    assert fits[10] > 97.0


def test_save_and_load_give_the_same_predictions(
    tmp_path: Path, fitted: FuselagePredictor, records: tuple[np.ndarray, ...]
) -> None:
    path = tmp_path / "predictor.json"
    fitted.save(path)
    loaded = FuselagePredictor.load(path)
    _, _, sensors, _ = records
    assert np.array_equal(loaded.predict(sensors[:500]), fitted.predict(sensors[:500]))
    assert loaded.model_.input_names == ("x1", "x3")
    assert loaded.model_.output_units == ("m",)


def test_errors() -> None:
    with pytest.raises(NotFittedError, match="not fitted yet"):
        FuselagePredictor().step(np.zeros(2))
    with pytest.raises(ValidationError, match="lead_samples: expected a non-negative integer"):
        FuselagePredictor(lead_samples=-1).fit(np.zeros((100, 2)), np.zeros((100, 1)), dt=0.01)
    with pytest.raises(
        ValidationError, match="fuselage: expected 100 samples like sensors, got 99"
    ):
        FuselagePredictor().fit(np.ones((100, 2)), np.ones((99, 1)), dt=0.01)
