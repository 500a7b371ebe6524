"""FuselagePredictor on the thesis 3-DOF chain: wing displacements in, fuselage out."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from fusevib.core.exceptions import DimensionError, NotFittedError, ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.identification import SubspaceID
from fusevib.identification.subspace import StabilityWarning, SubspaceMethod
from fusevib.io.models import StoredModel, model_to_dict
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
    assert fitted.score_outputs(sensors, fuselage)["z"] > 98.0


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
        fits[lead] = predictor.score_outputs(sensors_val, fuselage_val)["y1"]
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


def _signals(values: np.ndarray, names: list[str], dt: float = DT_3DOF_S) -> TimeSignals:
    return TimeSignals(dt * np.arange(values.shape[0]), values, tuple(names))


def test_fit_on_time_signals_takes_their_names_and_sample_time(
    records: tuple[np.ndarray, ...],
) -> None:
    sensors, fuselage, sensors_val, fuselage_val = records
    predictor = FuselagePredictor().fit(_signals(sensors, ["x1", "x3"]), _signals(fuselage, ["z"]))
    assert predictor.model_.dt == pytest.approx(DT_3DOF_S)
    assert predictor.model_.input_names == ("x1", "x3")
    assert predictor.model_.output_names == ("z",)
    # Scored on signals in another channel order: taken by name.
    swapped = _signals(sensors_val[:, ::-1], ["x3", "x1"])
    assert predictor.score_outputs(swapped, _signals(fuselage_val, ["z"]))["z"] > 98.0


def test_wrong_sample_time_is_refused(
    fitted: FuselagePredictor, records: tuple[np.ndarray, ...]
) -> None:
    _, _, sensors, fuselage = records
    slow = 2 * DT_3DOF_S
    with pytest.raises(
        ValidationError, match=r"sensors: sampled every 0\.002 s, expected 0\.001 s"
    ):
        fitted.score(_signals(sensors, ["x1", "x3"], slow), _signals(fuselage, ["z"], slow))
    with pytest.raises(ValidationError, match=r"dt: sampled every 0\.002 s, expected 0\.001 s"):
        fitted.score(sensors, fuselage, dt=slow)
    with pytest.raises(ValidationError, match=r"sensors\[1\]: sampled every 0.002 s"):
        FuselagePredictor().fit(
            [_signals(sensors, ["x1", "x3"]), _signals(sensors, ["x1", "x3"], slow)],
            [_signals(fuselage, ["z"]), _signals(fuselage, ["z"], slow)],
        )


def test_wrapped_estimator_is_cloned_not_fitted(records: tuple[np.ndarray, ...]) -> None:
    sensors, fuselage, _, _ = records
    estimator = SubspaceID(order=2, feedthrough=True, noise_model=False)
    predictor = FuselagePredictor(estimator=estimator).fit(sensors, fuselage, dt=DT_3DOF_S)
    assert predictor.order_ == 2
    assert predictor.estimator_ is not estimator
    assert not hasattr(estimator, "model_")


def test_step_checks_its_input(fitted: FuselagePredictor) -> None:
    fitted.reset()
    with pytest.raises(
        DimensionError, match=r"sample: expected shape \(2,\), one value per sensor"
    ):
        fitted.step(1.0)
    with pytest.raises(DimensionError, match=r"got shape \(3,\)"):
        fitted.step(np.zeros(3))
    with pytest.raises(
        ValidationError, match="sample: expected finite values, got nan for sensor 'x3'"
    ):
        fitted.step(np.array([0.0, np.nan]))
    # The documented opt-out skips the checks: NaN then propagates.
    assert np.isnan(fitted.step(np.array([0.0, np.nan]), check=False)).all()
    fitted.reset()


def test_reads_the_first_file_format(
    tmp_path: Path, fitted: FuselagePredictor, records: tuple[np.ndarray, ...]
) -> None:
    """A ``fusevib.predictor/1`` file (flat estimator parameters) still loads."""
    path = tmp_path / "old.json"
    old = {
        "format": "fusevib.predictor/1",
        "tool": "fusevib 0.1.0",
        "lead_samples": 0,
        "lead_time_s": 0.0,
        "fit_percent_training": fitted.fit_percent_,
        "parameters": {
            "order": "auto",
            "method": "moesp",
            "horizon": None,
            "max_order": 30,
            "lead_samples": 0,
            "feedthrough": True,
            "order_criterion": "singular-values",
        },
        "model": model_to_dict(StoredModel(model=fitted.model_)),
    }
    path.write_text(json.dumps(old), encoding="utf-8")
    loaded = FuselagePredictor.load(path)
    _, _, sensors, _ = records
    assert np.array_equal(loaded.predict(sensors[:200]), fitted.predict(sensors[:200]))
    assert loaded.estimator is not None
    assert loaded.estimator.get_params()["noise_model"] is False


def test_load_errors_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(ValidationError, match=r"predictor file .*missing\.json. does not exist"):
        FuselagePredictor.load(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "something"}', encoding="utf-8")
    with pytest.raises(ValidationError, match=r"predictor file bad\.json: expected format"):
        FuselagePredictor.load(bad)


def test_score_is_the_mean_of_the_output_fits(
    fitted: FuselagePredictor, records: tuple[np.ndarray, ...]
) -> None:
    """scikit-learn's contract: score(X, y) is one float, higher is better."""
    _, _, sensors, fuselage = records
    per_output = fitted.score_outputs(sensors, fuselage)
    score = fitted.score(sensors, fuselage)
    assert isinstance(score, float)
    assert score == pytest.approx(np.mean(list(per_output.values())), rel=1e-15)


def test_named_sensors_must_be_there(
    fitted: FuselagePredictor, records: tuple[np.ndarray, ...]
) -> None:
    """A model with channel names takes records by name, never silently by position."""
    _, _, sensors, fuselage = records
    renamed = _signals(sensors, ["a", "b"])
    with pytest.raises(ValidationError, match="sensors: expected the model's channels x1, x3"):
        fitted.predict(renamed)
    with pytest.raises(ValidationError, match="fuselage: expected the model's channels z; miss"):
        fitted.score(_signals(sensors, ["x1", "x3"]), _signals(fuselage, ["w"]))


def test_load_then_save_keeps_the_estimator(tmp_path: Path, records) -> None:
    """The estimator's parameters survive save -> load -> save, enums as enums."""
    sensors, fuselage, _, _ = records
    estimator = SubspaceID(order=4, method="cva", feedthrough=True, noise_model=False)
    original = FuselagePredictor(estimator=estimator).fit(sensors, fuselage, dt=DT_3DOF_S)
    first, second = tmp_path / "a.json", tmp_path / "b.json"
    original.save(first)
    loaded = FuselagePredictor.load(first)
    loaded.save(second)
    assert json.loads(first.read_text())["estimator"] == json.loads(second.read_text())["estimator"]
    params = FuselagePredictor.load(second).get_params()
    assert params["estimator__method"] is SubspaceMethod.CVA
    assert params["estimator__order"] == 4


def test_a_fitted_predictor_pickles(fitted: FuselagePredictor, records) -> None:
    import pickle

    _, _, sensors, _ = records
    again = pickle.loads(pickle.dumps(fitted))
    assert np.array_equal(again.predict(sensors[:300]), fitted.predict(sensors[:300]))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"lead_samples": 2.7}, r"lead_samples: expected a non-negative integer, got 2\.7"),
        ({"fit_percent_training": [1, 2]}, "fit_percent_training: expected a JSON object"),
        ({"estimator": {"class": "SubspaceID", "parameters": [1]}}, "estimator.parameters"),
        ({"estimator": {"class": "SubspaceID", "parameters": {"ordr": 3}}}, "estimator param"),
        (
            {"estimator": {"class": "SubspaceID", "parameters": {"method": "magic"}}},
            "estimator parameters: method: expected one of 'moesp'",
        ),
    ],
)
def test_a_damaged_predictor_file_is_named(
    tmp_path: Path, fitted: FuselagePredictor, change: dict, message: str
) -> None:
    path = tmp_path / "p.json"
    fitted.save(path)
    content = json.loads(path.read_text())
    content.update(change)
    path.write_text(json.dumps(content))
    with pytest.raises(ValidationError, match=message):
        FuselagePredictor.load(path)
