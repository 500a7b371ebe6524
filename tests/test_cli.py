"""The command line: exact forms users script, exit codes, one-line errors, no partial files."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from fusevib.analysis.modal import modal_analysis
from fusevib.cli import main
from fusevib.presets import thesis_3dof


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_modal_json(capsys):
    code, out, err = run(["modal", "--preset", "thesis-3dof", "--json"], capsys)
    assert code == 0, err
    data = json.loads(out)
    assert data["dof_labels"] == ["x1", "x2", "x3"]
    f = data["natural_frequencies_hz"]
    assert f == sorted(f)
    X = np.array(data["mode_shapes"])
    assert X.shape == (3, 3)  # rows = DOFs, columns = modes
    M = np.diag([2.0, 10.0, 2.0])
    np.testing.assert_allclose(X.T @ M @ X, np.eye(3), atol=1e-12)
    assert data["damping_ratios"] == pytest.approx([0.05] * 3)


def test_modal_table(capsys):
    code, out, _ = run(["modal"], capsys)
    assert code == 0
    assert "5.4974" in out


@pytest.mark.parametrize("load", ["step", "sine"])
def test_simulate_csv(tmp_path, capsys, load):
    target = tmp_path / f"{load}.csv"
    code, _, err = run(
        [
            "simulate",
            "--preset",
            "thesis-3dof",
            "--load",
            load,
            "--duration",
            "5",
            "--dt",
            "0.0005",
            "--out",
            str(target),
        ],
        capsys,
    )
    assert code == 0, err
    data = np.genfromtxt(target, delimiter=",", names=True)
    assert data.dtype.names == ("time", "x1", "x2", "x3")
    assert data.shape == (10001,)
    assert data["time"][0] == 0.0
    assert data["time"][-1] == pytest.approx(5.0)
    # From rest: zero at t = 0 up to the round-off of the closed form's cancelling terms.
    assert abs(data["x2"][0]) <= 1e-12 * np.abs(data["x2"]).max()


def test_simulate_methods_agree(tmp_path, capsys):
    paths = {}
    for method in ("modal", "state-space"):
        paths[method] = tmp_path / f"{method}.csv"
        code, _, err = run(
            [
                "simulate",
                "--load",
                "step",
                "--duration",
                "1",
                "--dt",
                "0.001",
                "--method",
                method,
                "--out",
                str(paths[method]),
            ],
            capsys,
        )
        assert code == 0, err
    a = np.loadtxt(paths["modal"], delimiter=",", skiprows=1)
    b = np.loadtxt(paths["state-space"], delimiter=",", skiprows=1)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(a).max())


def test_sine_reading_text_is_10_hz(tmp_path, capsys):
    target = tmp_path / "sine10.csv"
    code, _, err = run(
        [
            "simulate",
            "--load",
            "sine",
            "--sine-reading",
            "text",
            "--duration",
            "4",
            "--dt",
            "0.001",
            "--out",
            str(target),
        ],
        capsys,
    )
    assert code == 0, err
    data = np.loadtxt(target, delimiter=",", skiprows=1)
    steady = data[2000:, 2]  # fuselage, after the transients (time constants <= 0.58 s) decay
    spectrum = np.abs(np.fft.rfft(steady))
    frequencies = np.fft.rfftfreq(steady.size, d=0.001)
    assert frequencies[np.argmax(spectrum)] == pytest.approx(10.0, abs=0.5)


def test_frf_csv(tmp_path, capsys):
    target = tmp_path / "frf.csv"
    code, _, err = run(
        [
            "frf",
            "--preset",
            "thesis-3dof",
            "--fmin",
            "0",
            "--fmax",
            "40",
            "--n",
            "401",
            "--out",
            str(target),
        ],
        capsys,
    )
    assert code == 0, err
    data = np.genfromtxt(target, delimiter=",", names=True, deletechars="")
    assert len(data) == 401
    header = target.read_text().splitlines()[0].split(",")
    assert header[0] == "frequency_hz"
    assert len(header) == 1 + 3 * 2 * 2  # magnitude and phase for 3 outputs x 2 inputs
    flexibility = np.linalg.inv(thesis_3dof().model.K)
    assert data["x2/F_x1_mag"][0] == pytest.approx(flexibility[1, 0], rel=1e-12)
    modal = modal_analysis(thesis_3dof().model)
    peak = data["frequency_hz"][np.argmax(data["x2/F_x1_mag"])]
    assert peak == pytest.approx(modal.natural_frequencies_hz[0], abs=0.1)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["modal", "--preset", "nope"], "unknown preset 'nope'"),
        (["simulate", "--load", "gust", "--out", "{tmp}/x.csv"], "'--load'"),
        (
            ["simulate", "--dt", "-0.001", "--out", "{tmp}/x.csv"],
            "--dt: expected a positive number",
        ),
        (["simulate", "--dt", "nan", "--out", "{tmp}/x.csv"], "--dt: expected a finite number"),
        (
            ["simulate", "--duration", "inf", "--out", "{tmp}/x.csv"],
            "--duration: expected a finite",
        ),
        (["simulate", "--out", "{tmp}/no/such/dir/x.csv"], "--out: directory"),
        (["simulate", "--dt", "abc", "--out", "{tmp}/x.csv"], "--dt"),
        (
            ["frf", "--fmin", "10", "--fmax", "5", "--out", "{tmp}/x.csv"],
            "--fmax: expected a frequency above",
        ),
        (["frf", "--n", "1", "--out", "{tmp}/x.csv"], "--n: expected between 2"),
        (["nosuchcommand"], "No such command"),
        (
            ["simulate", "--dt", "2", "--duration", "1", "--out", "{tmp}/x.csv"],
            "--dt: expected a sample",
        ),
        (
            ["simulate", "--damping-ratio", "1.5", "--out", "{tmp}/x.csv"],
            "--damping-ratio: expected a ratio",
        ),
        (["modal", "--damping-ratio", "nan"], "--damping-ratio: expected a finite number"),
    ],
)
def test_usage_errors_one_line_exit_2_no_file(tmp_path, capsys, args, message):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    code, _out, err = run(args, capsys)
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err
    assert not (tmp_path / "x.csv").exists()


def test_help_has_examples(capsys):
    for command in ([], ["modal"], ["simulate"], ["frf"], ["reproduce"]):
        code, out, _ = run([*command, "--help"], capsys)
        assert code == 0
        assert "Example" in out


def test_console_script_entry_point(tmp_path):
    completed = subprocess.run(
        [sys.executable, "-m", "fusevib", "modal", "--preset", "bad"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert completed.returncode == 2
    assert (
        completed.stderr.strip()
        == "fusevib: error: preset: unknown preset 'bad'; expected one of: thesis-3dof"
    )
