"""Property tests: on any file, a reader returns or raises FusevibError, nothing else."""

from __future__ import annotations

import contextlib
import io
import json
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
import scipy.io
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fusevib.core.exceptions import FusevibError
from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel
from fusevib.io.aircraft_file import DEFAULT_TOML, parse_aircraft, read_aircraft
from fusevib.io.data import read_signals
from fusevib.io.layout_file import read_layout
from fusevib.io.models import StoredModel, model_to_dict, read_model
from fusevib.prediction.predictor import FuselagePredictor
from fusevib.prediction.predictor_file import load_predictor, predictor_to_dict
from tests.io.test_layout_file import LAYOUT

SETTINGS = settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("readers")


def _model() -> StateSpaceModel:
    return StateSpaceModel(
        A=np.eye(2) * 0.5,
        B=np.ones((2, 1)),
        C=np.ones((1, 2)),
        D=np.zeros((1, 1)),
        dt=0.01,
        input_names=("u",),
        output_names=("y",),
    )


def _valid_files() -> dict[str, bytes]:
    t = np.arange(20) * 0.1
    mat = io.BytesIO()
    scipy.io.savemat(mat, {"time": t, "u": np.sin(t), "s": {"a": 1}, "c": "text"})
    packed = io.BytesIO()
    scipy.io.savemat(packed, {"time": t, "u": np.sin(t)}, do_compression=True)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "x.nc"
        with scipy.io.netcdf_file(path, "w") as nc:
            nc.createDimension("time", t.size)
            nc.createDimension("channel", 2)
            nc.createVariable("time", "d", ("time",))[:] = t
            nc.createVariable("u", "f", ("time",))[:] = np.sin(t)
            nc.createVariable("gain", "i", ("channel",))[:] = [1, 2]
            nc.variables["u"].units = "N"
        netcdf = path.read_bytes()
    model = json.dumps(model_to_dict(StoredModel(model=_model()))).encode()
    predictor = json.dumps(predictor_to_dict(FuselagePredictor.from_model(_model()))).encode()
    return {
        "x.csv": b"time,u\n0,1\n0.1,2\n0.2,3\n",
        "x.mat": mat.getvalue(),
        "packed.mat": packed.getvalue(),
        "x.nc": netcdf,
        "x.json": model,
        "layout.toml": LAYOUT.encode(),
        "aircraft.toml": DEFAULT_TOML.encode(),
        "predictor.json": predictor,
    }


VALID = _valid_files()
READERS = {
    "x.csv": lambda p: read_signals(p, require_uniform=False),
    "x.mat": lambda p: read_signals(p, require_uniform=False),
    "packed.mat": lambda p: read_signals(p, require_uniform=False),
    "x.nc": lambda p: read_signals(p, require_uniform=False),
    "x.json": read_model,
    "layout.toml": read_layout,
    "aircraft.toml": read_aircraft,
    "predictor.json": load_predictor,
}


def _reads_or_refuses(path: Path) -> None:
    with contextlib.suppress(FusevibError):
        READERS[path.name](path)


@pytest.mark.parametrize("name", sorted(READERS))
@SETTINGS
@given(data=st.binary(max_size=400))
def test_random_bytes(folder: Path, name: str, data: bytes) -> None:
    path = folder / name
    path.write_bytes(data)
    _reads_or_refuses(path)


@st.composite
def _damaged(draw: st.DrawFn, name: str) -> bytes:
    """A valid file, truncated and with a few bytes changed (what a bad download gives)."""
    data = bytearray(VALID[name])
    data = data[: draw(st.integers(len(data) // 2, len(data)))]
    for _ in range(draw(st.integers(1, 4))):
        if data:
            data[draw(st.integers(0, len(data) - 1))] = draw(st.integers(0, 255))
    return bytes(data)


@pytest.mark.parametrize("name", sorted(VALID))
@SETTINGS
@given(data=st.data())
def test_damaged_valid_files(folder: Path, name: str, data: st.DataObject) -> None:
    path = folder / name
    path.write_bytes(data.draw(_damaged(name)))
    _reads_or_refuses(path)


_NAMES = st.one_of(
    st.sampled_from(["time", "F1", "z", "", '"q"', "1.5", "time", " a ", "é"]),
    st.text(alphabet="abcxyz_ 0123456789\"'", max_size=6),
)
_TOKENS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**30), 10**30).map(str),
    st.sampled_from(["nan", "inf", "-inf", "abc", "", " 1 ", '"2"', "1e999", "0x10", "1_0"]),
)


@st.composite
def _csv(draw: st.DrawFn) -> tuple[str, int, int]:
    """A CSV of random shape: its text, its data rows (not blank) and its header's columns."""
    names = draw(st.lists(_NAMES, min_size=1, max_size=5))
    rows = draw(
        st.lists(st.lists(_TOKENS, min_size=len(names) - 1, max_size=len(names) + 1), max_size=8)
    )
    newline = draw(st.sampled_from(["\n", "\r\n"]))
    lines = [",".join(names)] + [",".join(row) for row in rows]
    text = newline.join(lines) + draw(st.sampled_from(["", newline, newline * 3]))
    text = draw(st.sampled_from(["", "\ufeff"])) + text
    return text, sum(bool(line.strip()) for line in lines[1:]), len(names)  # blank: skipped


@SETTINGS
@given(case=_csv())
def test_random_csv_shapes(folder: Path, case: tuple[str, int, int]) -> None:
    text, n_rows, n_columns = case
    path = folder / "random.csv"
    path.write_bytes(text.encode())
    try:
        signals = read_signals(path, require_time=False, require_uniform=False)
    except FusevibError:
        return
    assert isinstance(signals, TimeSignals)
    has_time = "time" in [
        n.strip().strip('"') for n in text.lstrip("\ufeff").split("\n")[0].split(",")
    ]
    assert signals.values.shape == (n_rows, n_columns - has_time)


_TOML_VALUES = st.one_of(
    st.integers(-(10**30), 10**30).map(str),
    st.sampled_from(["0", "-1", "3", "1" + "0" * 400, "1" + "0" * 5000, "0x7fffffffffffffff"]),
    st.floats(allow_nan=True, allow_infinity=True).map(
        lambda v: {"nan": "nan", "inf": "inf", "-inf": "-inf"}.get(repr(v), repr(v))
    ),
    st.sampled_from(['"x"', '""', '"beam"', '"plate"', '"free"', "true", "false", "1979-05-27"]),
    st.sampled_from(["[]", "[1, 2]", "[1, 2, 3]", '["a", 1]', "[[1]]", "[nan, inf, 1]"]),
    st.sampled_from(["{}", "{a = 1}", "{x = {y = 2}}", "[{a = 1}]", "[1e300, 1e300, 1e300]"]),
)
_KEY = re.compile(r"^\s*#?\s*([A-Za-z_][A-Za-z0-9_]*)\s*=")


@st.composite
def _toml(draw: st.DrawFn, text: str) -> str:
    """``text`` with the values of a few keys (commented-out ones too) replaced at random."""
    lines = text.split("\n")
    keyed = [k for k, line in enumerate(lines) if _KEY.match(line)]
    for k in draw(st.lists(st.sampled_from(keyed), min_size=1, max_size=3)):
        key = _KEY.match(lines[k])
        assert key is not None
        lines[k] = f"{key.group(1)} = {draw(_TOML_VALUES)}"
    return "\n".join(lines)


@SETTINGS
@given(text=_toml(DEFAULT_TOML))
def test_random_aircraft_values(text: str) -> None:
    with contextlib.suppress(FusevibError):
        parse_aircraft(text, source="aircraft.toml")


@SETTINGS
@given(text=_toml(LAYOUT))
def test_random_layout_values(folder: Path, text: str) -> None:
    path = folder / "layout.toml"
    path.write_text(text, encoding="utf-8")
    _reads_or_refuses(path)
