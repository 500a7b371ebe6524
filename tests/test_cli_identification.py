"""`fusevib identify`, `compare` and `predict`: the forms scripts rely on, and clean failures."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main
from fusevib.io.tables import write_columns_csv

from .conftest import symmetric_3dof_eigenvalues
from .identification.conftest import DT_3DOF_S, noisy, three_dof


def _identify_args(data: Path, *extra: str) -> list[str]:
    """``fusevib identify DATA --input F1,F3 --output z EXTRA...``."""
    return ["identify", str(data), "--input", "F1,F3", "--output", "z", *extra]


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(scope="module")
def records(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """Estimation and validation CSVs of the 3-DOF chain: wing forces F1, F3 -> fuselage z."""
    folder = tmp_path_factory.mktemp("records")
    rng = np.random.default_rng(11)
    system = three_dof(outputs=(1,))
    paths = []
    for name in ("estimation", "validation"):
        u = rng.standard_normal((8000, 2))
        y = noisy(system.simulate(u), 40, rng)
        t = np.arange(u.shape[0]) * DT_3DOF_S
        path = folder / f"{name}.csv"
        write_columns_csv(path, ["time", "F1", "F3", "z"], np.column_stack([t, u, y]))
        paths.append(path)
    return paths[0], paths[1]


@pytest.mark.parametrize("suffix", [".json", ".mat"])
def test_identify_compare_predict(
    tmp_path: Path, records: tuple[Path, Path], capsys: pytest.CaptureFixture[str], suffix: str
) -> None:
    estimation, validation = records
    model = tmp_path / f"model{suffix}"
    code, out, err = run(
        _identify_args(estimation, "--order", "auto", "--method", "moesp", "--out", str(model)),
        capsys,
    )
    assert code == 0, err
    assert "order" in out
    if suffix == ".json":
        content = json.loads(model.read_text())
        assert content["inputs"] == ["F1", "F3"]
        assert content["outputs"] == ["z"]
        assert content["dt"] == pytest.approx(DT_3DOF_S)
        assert np.array(content["A"]).shape == (4, 4)  # minimal order of forces -> fuselage
        assert content["provenance"]["method"] == "moesp"
    code, out, err = run(["compare", str(model), str(validation), "--json"], capsys)
    assert code == 0, err
    fit = json.loads(out)["fit_percent"]
    assert set(fit) == {"z"}
    assert fit["z"] > 97.0
    predicted = tmp_path / "predicted.csv"
    code, _, err = run(["predict", str(model), str(validation), "--out", str(predicted)], capsys)
    assert code == 0, err
    header = predicted.read_text().splitlines()[0]
    assert header == "time,z"
    values = np.loadtxt(predicted, delimiter=",", skiprows=1)
    measured = np.loadtxt(validation, delimiter=",", skiprows=1)
    assert values.shape == (8000, 2)
    residual = np.linalg.norm(values[:, 1] - measured[:, 3])
    assert 100 * (
        1 - residual / np.linalg.norm(measured[:, 3] - measured[:, 3].mean())
    ) == pytest.approx(fit["z"])


def test_identify_with_refinement_and_given_order(
    tmp_path: Path, records: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    estimation, validation = records
    model = tmp_path / "m.json"
    code, out, err = run(
        _identify_args(
            estimation,
            "--order",
            "4",
            "--method",
            "cva",
            "--horizon",
            "30",
            "--refine",
            "--json",
            "--out",
            str(model),
        ),
        capsys,
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["refinement"]["cost_after"] <= summary["refinement"]["cost_before"]
    assert summary["horizon"] == {"past": 30, "future": 30}
    code, out, _ = run(["compare", str(model), str(validation), "--json", "--estimate-x0"], capsys)
    assert code == 0
    assert json.loads(out)["fit_percent"]["z"] > 97.0


def _write(path: Path, header: str, rows: np.ndarray) -> Path:
    path.write_text(
        header + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n"
    )
    return path


def _bad_files(folder: Path) -> dict[str, tuple[Path, list[str], str]]:
    rng = np.random.default_rng(2)
    t = np.arange(400) * 0.01
    u = rng.standard_normal((400, 2))
    y = np.cumsum(u[:, :1], axis=0)
    good = np.column_stack([t, u, y])
    nan = good.copy()
    nan[10, 3] = np.nan
    uneven = good.copy()
    uneven[5, 0] += 0.004
    backwards = good.copy()
    backwards[[5, 6], 0] = backwards[[6, 5], 0]
    twin = good.copy()
    twin[:, 2] = twin[:, 1]
    args = ["--input", "F1,F3", "--output", "z"]
    return {
        "nan": (
            _write(folder / "nan.csv", "time,F1,F3,z", nan),
            args,
            "line 12, column 'z' has a NaN or infinite value",
        ),
        "uneven": (
            _write(folder / "uneven.csv", "time,F1,F3,z", uneven),
            args,
            "time steps are not uniform",
        ),
        "backwards": (
            _write(folder / "back.csv", "time,F1,F3,z", backwards),
            args,
            "time must increase",
        ),
        "short": (
            _write(folder / "short.csv", "time,F1,F3,z", good[:40]),
            [*args, "--horizon", "20"],
            "too few samples for horizons past=20, future=20",
        ),
        "unknown": (
            _write(folder / "good.csv", "time,F1,F3,z", good),
            ["--input", "F1,F9", "--output", "z"],
            "--input: unknown column 'F9' in good.csv; its columns are: F1, F3, z",
        ),
        "singular": (
            _write(folder / "twin.csv", "time,F1,F3,z", twin),
            [*args, "--horizon", "5"],
            "data matrix is singular",
        ),
        "order": (
            folder / "good.csv",
            [*args, "--order", "many"],
            "--order: expected a positive integer or 'auto', got 'many'",
        ),
        "same": (
            folder / "good.csv",
            ["--input", "F1,z", "--output", "z"],
            "--output: 'z' is also an input",
        ),
        "missing": (folder / "none.csv", args, "DATA: file .* does not exist"),
    }


@pytest.mark.parametrize(
    "case",
    ["nan", "uneven", "backwards", "short", "unknown", "singular", "order", "same", "missing"],
)
def test_identify_bad_data_exits_2_with_one_line_and_no_model(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    data, args, message = _bad_files(tmp_path)[case]
    model = tmp_path / "model.json"
    code, _out, err = run(["identify", str(data), *args, "--out", str(model)], capsys)
    assert code == 2
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err
    assert re.search(message, err), err
    assert not model.exists()


def test_compare_refuses_data_at_another_sample_time(
    tmp_path: Path, records: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    estimation, _ = records
    model = tmp_path / "m.json"
    assert (
        run(
            _identify_args(estimation, "--order", "4", "--out", str(model)),
            capsys,
        )[0]
        == 0
    )
    slow = np.loadtxt(estimation, delimiter=",", skiprows=1)[::2]
    data = _write(tmp_path / "slow.csv", "time,F1,F3,z", slow)
    code, _, err = run(["compare", str(model), str(data)], capsys)
    assert code == 2
    assert "differs from the model's dt" in err
    code, _, err = run(
        ["predict", str(tmp_path / "nope.json"), str(data), "--out", str(tmp_path / "p.csv")],
        capsys,
    )
    assert code == 2
    assert "MODEL: file" in err
    assert not (tmp_path / "p.csv").exists()


def test_several_data_files_are_experiments_identified_together(
    tmp_path: Path, records: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    estimation, validation = records
    model = tmp_path / "m.json"
    code, out, err = run(
        [
            "identify",
            str(estimation),
            str(validation),
            "--input",
            "F1,F3",
            "--output",
            "z",
            "--order",
            "4",
            "--refine",
            "--json",
            "--out",
            str(model),
        ],
        capsys,
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["data"] == ["estimation.csv", "validation.csv"]
    assert summary["n_samples"] == [8000, 8000]
    code, out, _ = run(["compare", str(model), str(validation), "--json"], capsys)
    assert json.loads(out)["fit_percent"]["z"] > 97.0


def test_identify_reports_the_modes_and_can_skip_the_noise_model(
    tmp_path: Path, records: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    estimation, _ = records
    model = tmp_path / "m.json"
    code, out, err = run(
        _identify_args(
            estimation,
            "--no-noise-model",
            "--order-criterion",
            "validation",
            "--max-order",
            "8",
            "--json",
            "--out",
            str(model),
        ),
        capsys,
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["order_chosen"] == "auto (validation)"
    assert json.loads(model.read_text())["K"] is None
    # The symmetric modes of the chain (closed form, tests/conftest.py), seen at the fuselage.
    expected_hz = np.sqrt(symmetric_3dof_eigenvalues()[[0, 2]]) / (2 * np.pi)
    found = [m["natural_frequency_hz"] for m in summary["modal_parameters"]]
    assert np.allclose(found, expected_hz, rtol=1e-3)
    assert all(abs(m["damping_ratio"] - 0.05) < 0.005 for m in summary["modal_parameters"])
