import json

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.io.models import StoredModel, read_model, write_model


@pytest.fixture
def stored(rng: np.random.Generator) -> StoredModel:
    model = StateSpaceModel(
        A=rng.standard_normal((3, 3)) * 0.3,
        B=rng.standard_normal((3, 2)),
        C=rng.standard_normal((1, 3)),
        D=np.zeros((1, 2)),
        K=rng.standard_normal((3, 1)),
        dt=1e-3,
        input_names=("F1", "F3"),
        output_names=("z",),
        input_units=("N", ""),
        output_units=("m",),
    )
    return StoredModel(model=model, x0=rng.standard_normal(3), provenance={"method": "moesp"})


@pytest.mark.parametrize("suffix", [".json", ".mat"])
def test_round_trip_is_exact(tmp_path, stored: StoredModel, suffix: str) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / f"model{suffix}"
    write_model(path, stored)
    back = read_model(path)
    for name in ("A", "B", "C", "D", "K"):
        assert np.array_equal(getattr(back.model, name), getattr(stored.model, name)), name
    assert back.model.dt == stored.model.dt
    assert back.model.input_names == ("F1", "F3")
    assert back.model.input_units == ("N", "")
    assert back.x0 is not None
    assert stored.x0 is not None
    assert np.array_equal(back.x0, stored.x0)
    assert back.provenance == {"method": "moesp"}


def test_json_keys_are_the_documented_ones(tmp_path, stored: StoredModel) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "model.json"
    write_model(path, stored)
    content = json.loads(path.read_text())
    assert {"A", "B", "C", "D", "K", "dt", "inputs", "outputs", "x0", "provenance"} <= set(content)
    assert content["format"] == "fusevib.statespace/1"


def test_bad_model_files(tmp_path, stored: StoredModel) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "model.json"
    path.write_text("{not json")
    with pytest.raises(ValidationError, match=r"^model\.json is not valid JSON"):
        read_model(path)
    path.write_text(json.dumps({"format": "other"}))
    with pytest.raises(ValidationError, match=r"expected format 'fusevib\.statespace/1'"):
        read_model(path)
    write_model(path, stored)
    content = json.loads(path.read_text())
    del content["C"]
    path.write_text(json.dumps(content))
    with pytest.raises(ValidationError, match=r"^model\.json: missing key 'C'"):
        read_model(path)
    content["C"] = [[1.0, 2.0]]
    path.write_text(json.dumps(content))
    with pytest.raises(ValidationError, match="C: expected shape"):
        read_model(path)
    with pytest.raises(ValidationError, match=r"expected a .json or .mat file name"):
        write_model(tmp_path / "model.txt", stored)
