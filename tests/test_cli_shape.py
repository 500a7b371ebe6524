"""`fusevib shape VOLTAGES.csv --layout LAYOUT.toml --boundary ...`."""

from __future__ import annotations

import json
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main
from fusevib.io.tables import write_columns_csv
from fusevib.sensing.piezo import PatchLayout, patch_voltages

L, P, EI, N = 1.2, 100.0, 5.0e3, 12


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _layout_text(n: int = N, extra: str = "") -> str:
    edges = np.linspace(0.0, L, n + 1)
    rows = [f"h31 = 0.4e9\nh_s = 2e-3\nh_b = 0.02\n{extra}"]
    rows += [
        f"[[patch]]\nx_start = {round(float(a), 12)!r}\nx_end = {round(float(b), 12)!r}\n"
        for a, b in pairwise(edges)
    ]
    return "\n".join(rows)


@pytest.fixture
def files(tmp_path: Path) -> tuple[Path, Path]:
    layout_path = tmp_path / "layout.toml"
    layout_path.write_text(_layout_text())
    layout = PatchLayout.uniform(0.0, L, N, h_b=0.02)
    x = layout.boundaries
    slopes = np.vstack([s * P * x * (2 * L - x) / (2 * EI) for s in (1.0, 0.5)])  # two samples
    voltages = patch_voltages(slopes, layout)
    csv = tmp_path / "voltages.csv"
    write_columns_csv(
        csv, ["time", *[f"p{i}" for i in range(N)]], np.column_stack([[0.0, 0.1], voltages])
    )
    return csv, layout_path


def test_shape_json_and_csv(
    tmp_path: Path, files: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    csv, layout = files
    out = tmp_path / "w.csv"
    code, stdout, err = run(
        [
            "shape",
            str(csv),
            "--layout",
            str(layout),
            "--boundary",
            "cantilever",
            "--out",
            str(out),
            "--json",
        ],
        capsys,
    )
    assert code == 0, err
    result = json.loads(stdout)
    x = np.array(result["x"])
    w = np.array(result["deflection"])
    assert w.shape == (2, N + 1)
    exact = P * x**2 * (3 * L - x) / (6 * EI)
    assert np.allclose(w[0], exact, rtol=0, atol=0.25 / N**2 * exact[-1] * 1.01)
    assert np.allclose(w[1], 0.5 * w[0], rtol=1e-12)
    assert out.read_text().splitlines()[0].startswith("w@0,")


@pytest.mark.parametrize(
    ("layout_text", "message"),
    [
        (_layout_text(N - 1), f"expected {N - 1} voltage columns"),
        (_layout_text().replace("x_end = 0.1", "x_end = 0.0", 1), "expected x_end > x_start"),
        (_layout_text().replace("x_start = 0.1", "x_start = 0.05", 1), "overlaps patch 1"),
        (_layout_text(extra="colour = 'red'\n"), "unknown key 'colour'"),
        (_layout_text().replace("x_end = 0.1\n", "", 1), "missing key 'x_end'"),
    ],
)
def test_bad_layouts_exit_2(
    tmp_path: Path,
    files: tuple[Path, Path],
    capsys: pytest.CaptureFixture[str],
    layout_text: str,
    message: str,
) -> None:
    csv, _ = files
    layout = tmp_path / "bad.toml"
    layout.write_text(layout_text)
    code, _, err = run(
        ["shape", str(csv), "--layout", str(layout), "--boundary", "cantilever"], capsys
    )
    assert code == 2
    assert message in err, err
    assert "bad.toml" in err or "VOLTAGES" in err


def test_shape_modal_and_thesis_correction_options(
    files: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    csv, layout = files
    base = ["shape", str(csv), "--layout", str(layout), "--boundary", "cantilever", "--json"]
    code, stdout, err = run([*base, "--method", "modal", "--n-modes", "8"], capsys)
    assert code == 0, err
    result = json.loads(stdout)
    x, w = np.array(result["x"]), np.array(result["deflection"])
    exact = P * x**2 * (3 * L - x) / (6 * EI)
    # Eight cantilever modes fitted to twelve patches: within 1 % of the tip deflection.
    assert np.max(np.abs(w[0] - exact)) < 1e-2 * exact[-1]
    code, _, err = run([*base, "--method", "modal", "--n-modes", "13"], capsys)
    assert code == 2
    assert "--n-modes: expected 1 to 12" in err
    code, _, err = run([*base, "--thesis-correction", "2"], capsys)
    assert code == 2
    assert "--thesis-correction: only with --method thesis" in err
    # The Appendix B pattern numbers 30 patches: on 12 it is refused, saying why.
    code, _, err = run([*base, "--method", "thesis", "--thesis-correction", "2"], capsys)
    assert code == 2
    assert "--thesis-correction: Appendix B's references (patches 16 to 30) are for" in err
    assert "30-patch layout; this layout has 12 patches" in err
