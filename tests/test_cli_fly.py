"""`fusevib fly`, and its record fed to `fusevib predictor fit` / `predictor eval`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main
from fusevib.io.aircraft_file import DEFAULT_TOML
from fusevib.scenario import read_flight

N_ELEMENTS = 10


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(scope="module")
def aircraft(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The default aircraft with 10 elements (and so 10 patches) per wing, for speed."""
    path = tmp_path_factory.mktemp("aircraft") / "aircraft.toml"
    text = DEFAULT_TOML.replace("n_elements = 30 ", f"n_elements = {N_ELEMENTS} ")
    assert f"n_elements = {N_ELEMENTS} " in text
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def flights(aircraft: Path, tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Two turbulence flights without the high-pass (behind one, the sensors -> fuselage model
    holds the high-pass's inverse, an integrator: a pole on the unit circle, which the
    identification may reflect, with a warning)."""
    folder = tmp_path_factory.mktemp("flights")
    paths = []
    for seed in (1, 2):
        path = folder / f"flight{seed}.nc"
        args = [
            "fly",
            str(aircraft),
            "--turbulence",
            "moderate",
            "--duration",
            "60",
            "--high-pass",
            "0",
        ]
        assert main([*args, "--seed", str(seed), "--n-modes", "20", "--out", str(path)]) == 0
        paths.append(path)
    return paths


def test_fly_writes_a_flight_record(aircraft: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "gust.nc"
    code, stdout, err = run(
        [
            "fly",
            str(aircraft),
            "--gust",
            "20",
            "--duration",
            "4",
            "--n-modes",
            "10",
            "--out",
            str(out),
            "--json",
        ],
        capsys,
    )
    assert code == 0, err
    summary = json.loads(stdout)
    assert summary["n_samples"] == 801  # 4 s every 5 ms, both ends
    assert summary["sensors"][0] == "V_R1"
    assert summary["sensors"][-1] == f"V_L{N_ELEMENTS}"
    record = read_flight(out)
    assert record.n_samples == 801
    assert record.disturbance is not None
    assert record.disturbance.names == ("w", "p")
    assert summary["fuselage_rms"]["z"] == pytest.approx(
        float(np.sqrt(np.mean(record.fuselage.channel("z") ** 2)))
    )


def test_predictor_fit_and_eval_on_flight_records(flights: list[Path], tmp_path: Path, capsys):
    predictor = tmp_path / "predictor.json"
    code, stdout, err = run(
        [
            "predictor",
            "fit",
            str(flights[0]),
            "--sensors",
            "V_*",
            "--outputs",
            "z,rx,ry",
            "--order",
            "10",
            "--out",
            str(predictor),
            "--json",
        ],
        capsys,
    )
    assert code == 0, err
    assert json.loads(stdout)["order"] == 10
    stored = json.loads(predictor.read_text(encoding="utf-8"))
    assert stored["model"]["inputs"] == [f"V_{s}{k}" for s in "RL" for k in range(1, 11)]
    code, stdout, err = run(
        ["predictor", "eval", str(predictor), str(flights[1]), "--json"], capsys
    )
    assert code == 0, err
    fits = json.loads(stdout)["fit_percent"]
    assert min(fits.values()) > 90.0


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--turbulence", "light", "--gust", "20"], "--turbulence, --gust: expected exactly one"),
        ([], "--turbulence, --gust: expected exactly one"),
        (["--gust", "-20"], "--gust: expected a positive number"),
        (["--turbulence", "light", "--high-pass", "-1"], "--high-pass: expected a positive"),
        (["--turbulence", "light", "--dt", "0"], "--dt: expected a positive number"),
        (["--turbulence", "light", "--airspeed", "nan"], "--airspeed: expected a finite number"),
        (["--turbulence", "light", "--altitude", "5000"], "--altitude: expected 3.048 m"),
        (["--turbulence", "severe", "--n-modes", "0"], "--n-modes: expected a positive integer"),
        (["--turbulence", "light", "--layout", "missing.toml"], "--layout:"),
        (["--gust", "10", "--seed", "-1"], "--seed: expected a non-negative integer, got -1"),
        (["--gust", "10", "--gust-start", "5"], "--gust-start: the gust starts at 5.0 s"),
    ],
)
def test_fly_errors(aircraft: Path, tmp_path: Path, capsys, extra: list[str], message: str):
    out = tmp_path / "flight.nc"
    code, _, err = run(["fly", str(aircraft), *extra, "--duration", "2", "--out", str(out)], capsys)
    assert code == 2
    assert message in err
    assert "Traceback" not in err
    assert not out.exists()


def test_fly_refuses_other_outputs_and_missing_aircraft(aircraft: Path, tmp_path: Path, capsys):
    code, _, err = run(["fly", str(aircraft), "--turbulence", "light", "--out", "f.csv"], capsys)
    assert code == 2
    assert "--out: expected a .nc file name, got 'f.csv'" in err
    code, _, err = run(
        [
            "fly",
            str(tmp_path / "none.toml"),
            "--turbulence",
            "light",
            "--out",
            str(tmp_path / "f.nc"),
        ],
        capsys,
    )
    assert code == 2
    assert "AIRCRAFT:" in err


def test_fly_refuses_a_binary_aircraft_file(tmp_path: Path, capsys) -> None:
    binary = tmp_path / "a.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    code, _, err = run(
        ["fly", str(binary), "--gust", "10", "--out", str(tmp_path / "f.nc")], capsys
    )
    assert code == 2
    assert "AIRCRAFT: a.toml: not UTF-8 text" in err


def test_predictor_fit_names_the_file_sampled_at_another_rate(
    flights: list[Path], tmp_path: Path, capsys
) -> None:
    """Two records at 5 ms and 10 ms: refused, naming the second file."""
    from fusevib.scenario import read_flight

    record = read_flight(flights[1])
    coarse = tmp_path / "coarse.csv"
    from fusevib.core.signals import TimeSignals
    from fusevib.io.tables import write_signals_csv

    every_other = TimeSignals(
        record.time[::2], record.sensors.values[::2], record.sensors.names, record.sensors.units
    )
    fuselage = record.fuselage.select(["z"])
    joined = TimeSignals(
        every_other.time,
        np.hstack([every_other.values, fuselage.values[::2]]),
        (*every_other.names, "z"),
    )
    write_signals_csv(coarse, joined)
    out = tmp_path / "p.json"
    code, _, err = run(
        [
            "predictor",
            "fit",
            str(flights[0]),
            str(coarse),
            "--sensors",
            "V_*",
            "--outputs",
            "z",
            "--order",
            "4",
            "--out",
            str(out),
        ],
        capsys,
    )
    assert code == 2
    assert "DATA coarse.csv: sampled every 0.01 s, expected 0.005 s" in err
    assert not out.exists()
