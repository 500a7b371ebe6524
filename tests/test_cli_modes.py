"""`fusevib modes`: the measured beam, a synthetic NetCDF file, and the one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import scipy.signal

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.cli import main
from fusevib.report.gvt import GVT_DATA

BEAM = GVT_DATA / "beam_frf.uff"


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def beam_peaks() -> np.ndarray:
    """Peak picking of sum |H| over the beam's three FRFs, independently of fusevib."""
    import pyuff

    sets = pyuff.UFF(str(BEAM)).read_sets()
    f = np.real(sets[0]["x"])
    total = np.log(sum(np.abs(s["data"]) for s in sets))
    peaks, _ = scipy.signal.find_peaks(total, prominence=1.0)
    return np.asarray(f[peaks])


def test_beam_json_lists_the_modes_and_writes_them(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fusevib.io.uff import read_uff

    out, plot = tmp_path / "modes.uff", tmp_path / "stab.png"
    args = ["modes", str(BEAM), "--method", "lscf", "--fmin", "10", "--fmax", "1000"]
    code, stdout, stderr = run([*args, "--json", "--out", str(out), "--plot", str(plot)], capsys)
    assert code == 0, stderr
    data = json.loads(stdout)
    assert data["method"] == "lscf"
    assert data["quantity"] == "accelerance"  # from the UFF ordinate data type (12)
    assert data["dof_labels"] == ["1+x", "2+x", "3+x"]
    assert data["reference_labels"] == ["1+x"]
    fn = np.array(data["natural_frequencies_hz"])
    assert np.all(np.diff(fn) > 0)
    peaks = beam_peaks()
    assert fn.shape == peaks.shape == (6,)
    assert np.max(np.abs(fn - peaks)) <= 1.0
    assert len(data["damping_ratios"]) == 6
    shapes = np.array(data["mode_shapes"]["real"]) + 1j * np.array(data["mode_shapes"]["imag"])
    assert shapes.shape == (3, 6)
    written = read_uff(out).modes
    assert written is not None
    # Data set 55 keeps 6 significant digits.
    np.testing.assert_allclose(written.natural_frequencies_hz, fn, rtol=1e-5)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The modes file holds no FRFs: as input it is a user error.
    code, _, stderr = run(["modes", str(out)], capsys)
    assert code == 2
    assert "FILE: modes.uff: no FRF records" in stderr


def test_netcdf_input_and_the_subspace_route(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fusevib.io.frf_file import write_frf_netcdf

    M = np.diag([1.0, 2.0, 1.5])
    K = 4.0e4 * np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    Cd = 0.5 * M + 1.0e-4 * K
    f = np.linspace(2.0, 60.0, 150)
    H = np.stack(
        [np.linalg.solve(K - w**2 * M + 1j * w * Cd, np.eye(3)[:, :1]) for w in 2 * np.pi * f]
    )
    labels = ("1+z", "2+z", "3+z")
    frf = FrequencyResponse(f, H, labels, ("1+z",), ("m",) * 3, ("N",))
    path = tmp_path / "frf.nc"
    write_frf_netcdf(path, frf)
    n = 3
    state = np.block(
        [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, Cd)]]
    )
    lam = scipy.linalg.eig(state, right=False)
    lam = lam[lam.imag > 0]
    exact = np.sort(np.abs(lam) / (2 * np.pi))
    for method in ("subspace", "lscf"):
        code, stdout, stderr = run(
            ["modes", str(path), "--method", method, "--max-order", "16", "--json"], capsys
        )
        assert code == 0, stderr
        data = json.loads(stdout)
        assert data["quantity"] == "receptance"
        np.testing.assert_allclose(data["natural_frequencies_hz"], exact, rtol=1e-6)


def test_table_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, stdout, _ = run(["modes", str(BEAM), "--fmin", "10", "--n-modes", "3"], capsys)
    assert code == 0
    assert "frequency (Hz)" in stdout
    rows = [line.split("│")[1].strip() for line in stdout.splitlines() if line.startswith("│")]
    assert rows == ["1", "2", "3"]


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--fmin", "500", "--fmax", "100"], "--fmin: expected below --fmax"),
        (["--fmin", "10", "--n-modes", "60"], "--n-modes: asked for 60 modes"),
        (["--max-order", "2"], "--max-order: expected an integer >= 4"),
    ],
)
def test_bad_options_exit_2_with_one_line(
    extra: list[str], match: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, stderr = run(["modes", str(BEAM), *extra], capsys)
    assert code == 2
    assert stderr.count("\n") == 1
    assert match in stderr


def test_bad_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "junk.uff"
    bad.write_text("not a universal file\n", encoding="utf-8")
    code, _, stderr = run(["modes", str(bad)], capsys)
    assert code == 2
    assert stderr.count("\n") == 1
    assert stderr.startswith("fusevib: error: FILE: ")
    code, _, stderr = run(["modes", str(tmp_path / "missing.uff")], capsys)
    assert code == 2
    assert "does not exist" in stderr


def test_existing_out_needs_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "modes.uff"
    out.write_text("keep me", encoding="utf-8")
    code, _, stderr = run(["modes", str(BEAM), "--out", str(out)], capsys)
    assert code == 2
    assert "--out:" in stderr
    assert "--force" in stderr
    assert out.read_text(encoding="utf-8") == "keep me"
    code, _, stderr = run(["modes", str(BEAM), "--out", str(tmp_path / "m.txt")], capsys)
    assert code == 2
    assert "--out: expected a .uff or .unv file name" in stderr
