"""The file-to-model workflows: errors name the Python argument and the record's source."""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.estimator import SubspaceID
from fusevib.identification.subspace import SubspaceMethod
from fusevib.identification.workflow import compare_signals, identify_signals, predict_signals
from fusevib.io.models import StoredModel

from .conftest import noisy, random_modal_system


def _record(dt: float = 0.01, n: int = 50) -> TimeSignals:
    rng = np.random.default_rng(0)
    return TimeSignals(
        time=dt * np.arange(n), values=rng.standard_normal((n, 3)), names=("F1", "F3", "z")
    )


@pytest.fixture
def stored() -> StoredModel:
    model = StateSpaceModel(
        A=[[0.5]],
        B=[[1.0]],
        C=[[1.0]],
        D=[[0.0]],
        dt=0.01,
        input_names=("F1",),
        output_names=("w",),
    )
    return StoredModel(model=model)


@pytest.mark.parametrize(
    ("records", "inputs", "outputs", "message"),
    [
        (
            [_record()],
            ("F1", "F9"),
            ("z",),
            r"^input_names: unknown column 'F9' in a\.csv; its columns are: F1, F3, z$",
        ),
        ([_record()], ("F1",), ("y",), r"^output_names: unknown column 'y' in a\.csv"),
        ([_record()], ("F1", "z"), ("z",), r"^output_names: 'z' is also an input$"),
        (
            [_record(), _record(dt=0.02)],
            ("F1",),
            ("z",),
            r"^records: b\.csv is sampled every 0\.02 s, a\.csv every 0\.01 s; resample",
        ),
    ],
)
def test_identify_errors_name_the_argument_and_the_file(
    records: list[TimeSignals], inputs: tuple[str, ...], outputs: tuple[str, ...], message: str
) -> None:
    with pytest.raises(ValidationError, match=message):
        identify_signals(
            records,
            inputs,
            outputs,
            estimator=SubspaceID(order=2, method=SubspaceMethod.MOESP),
            sources=["a.csv", "b.csv"][: len(records)],
        )


def test_compare_and_predict_name_the_model_columns_they_miss(stored: StoredModel) -> None:
    record = _record()
    with pytest.raises(ValidationError, match=r"^model outputs: unknown column 'w' in v\.csv"):
        compare_signals(stored, record, source="v.csv")
    with pytest.raises(
        ValidationError, match=r"^estimate_x0 \(outputs\): unknown column 'w' in v\.csv"
    ):
        predict_signals(stored, record, estimate_x0=True, source="v.csv")
    predicted = predict_signals(stored, record)
    assert predicted.names == ("w",)
    no_input = record.select(["F3", "z"])
    with pytest.raises(ValidationError, match=r"^model inputs: unknown column 'F1' in signals"):
        predict_signals(stored, no_input)
    with pytest.raises(
        ValidationError, match=r"^v\.csv: sample time 0\.02 s differs from the model's dt"
    ):
        predict_signals(stored, _record(dt=0.02), source="v.csv")


def test_identify_wraps_the_estimator_it_is_given() -> None:
    """The estimator is cloned, and the provenance states its parameters and the order used."""
    rng = np.random.default_rng(3)
    system = random_modal_system(1, 1, 1, rng)  # one mode: two states
    u = rng.standard_normal((2000, 1))
    record = TimeSignals(
        np.arange(2000.0), np.hstack([u, noisy(system.simulate(u), 40, rng)]), ("F1", "z")
    )
    given = SubspaceID(order=2, method=SubspaceMethod.CVA, noise_model=False)
    result = identify_signals([record], ("F1",), ("z",), estimator=given, sources=["a.csv"])
    assert not hasattr(given, "model_")
    provenance = result.stored.provenance
    assert provenance["method"] == "cva"
    assert provenance["order"] == result.stored.model.n_states == 2
    assert provenance["order_chosen"] == "given"
    assert provenance["noise_model"] is False
