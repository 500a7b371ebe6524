"""`fusevib predictor fit` and `fusevib predictor eval`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main
from fusevib.io.tables import write_columns_csv

from .identification.conftest import DT_3DOF_S, noisy, three_dof


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(scope="module")
def flights(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    folder = tmp_path_factory.mktemp("flights")
    rng = np.random.default_rng(9)
    system = three_dof(outputs=(0, 1, 2))
    paths = []
    for name in ("train", "check"):
        x = system.simulate(rng.standard_normal((10000, 2)))
        wings = noisy(x[:, [0, 2]], 40, rng)
        t = np.arange(10000) * DT_3DOF_S
        path = folder / f"{name}.csv"
        write_columns_csv(path, ["time", "s1", "s2", "z"], np.column_stack([t, wings, x[:, 1]]))
        paths.append(path)
    return paths


def test_fit_then_eval(
    tmp_path: Path, flights: list[Path], capsys: pytest.CaptureFixture[str]
) -> None:
    predictor = tmp_path / "predictor.json"
    code, out, err = run(
        [
            "predictor",
            "fit",
            str(flights[0]),
            "--sensors",
            "s1,s2",
            "--outputs",
            "z",
            "--lead-samples",
            "5",
            "--json",
            "--out",
            str(predictor),
        ],
        capsys,
    )
    assert code == 0, err
    assert json.loads(out)["lead_time_s"] == pytest.approx(0.005)
    code, out, err = run(["predictor", "eval", str(predictor), str(flights[1]), "--json"], capsys)
    assert code == 0, err
    result = json.loads(out)
    assert result["fit_percent"]["z"] > 97.0
    assert result["lead_time_s"] == pytest.approx(0.005)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--sensors", "s1,s9", "--outputs", "z"], "--sensors: unknown column 's9'"),
        (["--sensors", "s1,s2", "--outputs", "z", "--lead-samples", "-3"], "--lead-samples"),
        (["--sensors", "s1,s2", "--outputs", "z", "--order", "x"], "--order"),
    ],
)
def test_fit_errors(
    tmp_path: Path,
    flights: list[Path],
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    message: str,
) -> None:
    predictor = tmp_path / "predictor.json"
    code, _, err = run(
        ["predictor", "fit", str(flights[0]), *extra, "--out", str(predictor)], capsys
    )
    assert code == 2
    assert message in err
    assert not predictor.exists()
