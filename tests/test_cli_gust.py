"""`fusevib gust turbulence` and `fusevib gust discrete`: the forms scripts rely on."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("model", ["dryden", "vonkarman"])
def test_turbulence_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str], model: str) -> None:
    target = tmp_path / "turb.csv"
    args = [
        "gust",
        "turbulence",
        "--model",
        model,
        "--altitude",
        "100",
        "--airspeed",
        "25",
        "--severity",
        "moderate",
        "--duration",
        "20",
        "--dt",
        "0.01",
        "--seed",
        "4",
        "--out",
        str(target),
    ]
    code, _, err = run(args, capsys)
    assert code == 0, err
    assert target.read_text().splitlines()[0] == "time,u,v,w,p,q,r"
    data = np.loadtxt(target, delimiter=",", skiprows=1)
    assert data.shape == (2001, 7)
    assert data[1, 0] == pytest.approx(0.01)
    again = tmp_path / "again.csv"
    assert run([*args[:-1], str(again)], capsys)[0] == 0
    assert again.read_bytes() == target.read_bytes()  # seeded


def test_discrete_gust_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "gust.csv"
    code, _, err = run(
        [
            "gust",
            "discrete",
            "--gradient-length",
            "107",
            "--airspeed",
            "50",
            "--duration",
            "6",
            "--dt",
            "0.01",
            "--start",
            "1",
            "--out",
            str(target),
        ],
        capsys,
    )
    assert code == 0, err
    data = np.loadtxt(target, delimiter=",", skiprows=1)
    # CS 25.341: at H = 107 m, sea level, F_g = 1 the peak is U_ref = 17.07 m/s (an up-gust: w < 0).
    assert data[:, 1].min() == pytest.approx(-17.07, rel=1e-6)
    assert data[np.argmin(data[:, 1]), 0] == pytest.approx(1.0 + 107 / 50, abs=0.005)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            [
                "turbulence",
                "--altitude",
                "900",
                "--airspeed",
                "25",
                "--duration",
                "1",
                "--dt",
                "0.01",
            ],
            "altitude: expected",
        ),
        (
            [
                "turbulence",
                "--altitude",
                "100",
                "--airspeed",
                "-1",
                "--duration",
                "1",
                "--dt",
                "0.01",
            ],
            "airspeed: expected a positive",
        ),
        (
            [
                "turbulence",
                "--altitude",
                "100",
                "--airspeed",
                "25",
                "--duration",
                "1",
                "--dt",
                "0.01",
                "--seed",
                "-2",
            ],
            "seed",
        ),
        (
            [
                "turbulence",
                "--altitude",
                "100",
                "--airspeed",
                "25",
                "--duration",
                "1",
                "--dt",
                "0.01",
                "--severity",
                "extreme",
            ],
            "severity",
        ),
        (
            [
                "discrete",
                "--gradient-length",
                "0",
                "--airspeed",
                "25",
                "--duration",
                "1",
                "--dt",
                "0.01",
            ],
            "gradient_length",
        ),
    ],
)
def test_gust_errors_exit_2_without_a_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    target = tmp_path / "out.csv"
    code, _, err = run(["gust", *args, "--out", str(target)], capsys)
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert not target.exists()
