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


# Each test below names the behaviour before the readers were hardened (issue 14).


def _predictor_dict(stored: StoredModel) -> dict:  # type: ignore[type-arg]
    from fusevib.prediction.predictor import FuselagePredictor
    from fusevib.prediction.predictor_file import predictor_to_dict

    return predictor_to_dict(FuselagePredictor.from_model(stored.model))


def test_model_json_with_a_byte_order_mark_is_read(tmp_path, stored: StoredModel) -> None:  # type: ignore[no-untyped-def]
    # Before: "model.json is not valid JSON: Unexpected UTF-8 BOM".
    path = tmp_path / "model.json"
    write_model(path, stored)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert read_model(path).model.input_names == ("F1", "F3")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        # Before: the codec's message, without the byte's place in the file.
        (b'{"A": "\xff"}', r"^model\.json: not UTF-8 text \(byte 7\); expected a fusevib model"),
        # Before: "... is not valid JSON: Expecting ',' delimiter: line 2 column 1 (char 8)".
        (b'{"A": 1\n"B": 2}', r"^model\.json is not valid JSON \(line 2, column 1\): Expecting"),
        # Before: ValueError (int digit limit) escaped.
        (b'{"A": ' + b"1" * 5000 + b"}", r"^model\.json is not valid JSON: Exceeds the limit"),
        # Before: RecursionError escaped.
        (b"[" * 100_000, r"^model\.json is not valid JSON: maximum recursion depth"),
        # Before: "expected a JSON object" without saying what was found.
        (b"[1, 2]", r"^model\.json: expected a JSON object, got list$"),
    ],
)
def test_bad_json_is_a_named_error(tmp_path, text: bytes, message: str) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "model.json"
    path.write_bytes(text)
    with pytest.raises(ValidationError, match=message):
        read_model(path)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        # Before: TypeError or ValueError from dict([...]) escaped.
        ("provenance", [1, 2], r"provenance: expected a JSON object, got list"),
        # Before: "model.json: 'int' object is not iterable".
        ("inputs", 5, r"inputs: expected a list of names, got 5"),
        # Before: OverflowError (an integer too large for a float) escaped.
        ("D", [[10**400, 0.0]], r"^model\.json: int too large to convert to float"),
        ("dt", "fast", r"^model\.json: dt: expected"),  # unchanged (a guard)
    ],
)
def test_json_of_the_wrong_structure_is_a_named_error(  # type: ignore[no-untyped-def]
    tmp_path, stored: StoredModel, key: str, value: object, message: str
) -> None:
    path = tmp_path / "model.json"
    write_model(path, stored)
    content = json.loads(path.read_text())
    content[key] = value
    path.write_text(json.dumps(content))
    with pytest.raises(ValidationError, match=message):
        read_model(path)


def test_damaged_mat_model_is_a_named_error(tmp_path, stored: StoredModel) -> None:  # type: ignore[no-untyped-def]
    # Before: MatReadError ("Mat file appears to be truncated") escaped.
    path = tmp_path / "model.mat"
    write_model(path, stored)
    path.write_bytes(path.read_bytes()[:100])
    with pytest.raises(ValidationError, match=r"^model\.mat: cannot read MATLAB file"):
        read_model(path)


def test_a_huge_sparse_json_is_refused_before_reading(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    # Before: json.loads of the whole 10 GiB.
    path = tmp_path / "model.json"
    with path.open("wb") as handle:
        handle.truncate(10 * 2**30)
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "8G")
    with pytest.raises(ValidationError, match=r"^model\.json: 10 GiB of JSON .* need about 240"):
        read_model(path)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        # Before: json.JSONDecodeError "Unexpected UTF-8 BOM" (as ValidationError); now read.
        (None, None),
        # Unchanged (a guard): an array where the object belongs.
        ("[]", r"expected format 'fusevib\.predictor/2', got None"),
        # Before: NaN was accepted as the lead time.
        ({"lead_time_s": float("nan")}, r"lead_time_s: expected a number >= 0 \(s\), got nan"),
        # Before: any value was stored, to fail when a report formatted it.
        ({"fit_percent_training": {"z": "high"}}, r"fit_percent_training: z: expected a number"),
        ({"model": [1]}, r"expected a JSON object, got list"),
    ],
)
def test_bad_predictor_files_are_named_errors(  # type: ignore[no-untyped-def]
    tmp_path, stored: StoredModel, change: object, message: str | None
) -> None:
    from fusevib.prediction.predictor_file import load_predictor

    content = _predictor_dict(stored)
    if isinstance(change, dict):
        content.update(change)
    path = tmp_path / "fuselage.json"
    text = json.dumps(content if change != "[]" else [])
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    if message is None:
        assert load_predictor(path).lead_samples_ == 0
        return
    with pytest.raises(ValidationError, match=r"^predictor file fuselage\.json: " + message):
        load_predictor(path)
