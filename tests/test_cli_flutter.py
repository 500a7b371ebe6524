"""`fusevib flutter`: the Goland wing's flutter point from the command line, and bad input."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from fusevib.cli import main
from fusevib.cli.flutter import parse_speeds
from fusevib.core.exceptions import FusevibError
from tests.aero.goland import FLUTTER_FREQUENCY_RAD_S, FLUTTER_SPEED_M_S, GOLAND_PATH


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_goland_flutter_speed_and_frequency_as_json(tmp_path: Path, capsys) -> None:
    # Goland, J. Applied Mechanics 12 (1945) A197-A208: 137 m/s, 70.7 rad/s at sea level
    # (Patil, Hodges & Cesnik, J. Aircraft 38 (2001) 88-94, quote these). Within 3 %.
    out = tmp_path / "vg.csv"
    args = ["flutter", str(GOLAND_PATH), "--speeds", "120:150:4", "--n-modes", "4"]
    code, text, err = run([*args, "--json", "--out", str(out)], capsys)
    assert code == 0, err
    summary = json.loads(text)
    assert set(summary) == {"flutter_speed_m_s", "flutter_frequency_hz", "divergence_speed_m_s"}
    assert summary["flutter_speed_m_s"] == pytest.approx(FLUTTER_SPEED_M_S, rel=0.03)
    omega = 2.0 * math.pi * summary["flutter_frequency_hz"]
    assert omega == pytest.approx(FLUTTER_FREQUENCY_RAD_S, rel=0.03)
    assert summary["divergence_speed_m_s"] is None
    rows = list(csv.reader(out.read_text(encoding="utf-8").splitlines()))
    modes = [[f"f{r}_hz", f"zeta{r}"] for r in range(1, 5)]
    assert rows[0] == ["speed_m_s"] + [name for pair in modes for name in pair]
    assert [float(r[0]) for r in rows[1:]] == [120.0, 130.0, 140.0, 150.0]


def test_the_table_says_none_in_range(capsys) -> None:
    code, text, err = run(
        [
            "flutter",
            str(GOLAND_PATH),
            "--speeds",
            "20:40:2",
            "--n-modes",
            "2",
            "--altitude",
            "1000",
        ],
        capsys,
    )
    assert code == 0, err
    assert "none in range" in text
    assert "flutter speed" in text


@pytest.mark.parametrize(
    ("speeds", "detail"),
    [
        ("100:160", "got '100:160'"),
        ("a:b:3", "got 'a:b:3'"),
        ("160:100:5", "0 < START < STOP"),
        ("100:160:1", "N >= 2"),
        ("100:160:2.5", "got '100:160:2.5'"),
        ("0:100:3", "0 < START"),
    ],
)
def test_bad_speeds_exit_2_naming_the_option(speeds: str, detail: str, capsys) -> None:
    code, _, err = run(["flutter", str(GOLAND_PATH), "--speeds", speeds], capsys)
    assert code == 2
    assert "--speeds: expected START:STOP:N" in err
    assert detail in err
    assert "Traceback" not in err


def test_other_mistakes_exit_2(tmp_path: Path, capsys) -> None:
    code, _, err = run(
        ["flutter", str(GOLAND_PATH), "--speeds", "1:2:2", "--density", "1", "--altitude", "0"],
        capsys,
    )
    assert code == 2
    assert "--density: give either --density or --altitude" in err
    code, _, err = run(
        ["flutter", str(GOLAND_PATH), "--speeds", "1:2:2", "--density", "-1"], capsys
    )
    assert code == 2
    assert "--density: expected a positive number" in err
    code, _, err = run(["flutter", str(GOLAND_PATH), "--speeds", "1:2:2", "--n-modes", "0"], capsys)
    assert code == 2
    assert "--n-modes: expected an integer from 1 to" in err
    missing = tmp_path / "nowhere" / "vg.csv"
    code, _, err = run(
        ["flutter", str(GOLAND_PATH), "--speeds", "1:2:2", "--out", str(missing)], capsys
    )
    assert code == 2
    assert "--out: directory" in err
    code, _, err = run(["flutter", str(tmp_path / "absent.toml"), "--speeds", "1:2:2"], capsys)
    assert code == 2
    assert "absent.toml" in err


def test_parse_speeds() -> None:
    assert parse_speeds(" 50 : 200 : 31 ") == (50.0, 200.0, 31)
    with pytest.raises(FusevibError, match="--speeds: expected START:STOP:N"):
        parse_speeds("inf:200:3")


def test_a_flying_goland_wing_flutters_where_goland_says(tmp_path: Path, capsys) -> None:
    # The Goland wing on a 1e7 kg fuselage, flying (kind = "flight", no drag, and gravity so
    # small that the trim lift is negligible, as the file needs a positive one): the
    # fuselage hardly moves (a small tail 5 m aft trims it), so the command's flying branch
    # (re-trimmed at each speed, rigid modes free, --n-modes elastic ones tracked) must find
    # Goland's (1945) 137 m/s and 70.7 rad/s within 3 %, as the clamped wing does.
    text = GOLAND_PATH.read_text(encoding="utf-8")
    text = text.replace('kind = "fixed"', 'kind = "flight"')
    text = text.replace("length = 0.1 ", "length = 10.0 ").replace("mass = 1.0 ", "mass = 1.0e7 ")
    text = text.replace("height = 0.01 ", "height = 10.0 ")
    text += (
        "\n[flight]\nairspeed = 130.0\ndensity = 1.225\ndrag_coefficient = 0.0\ngravity = 1e-6\n"
    )
    text += "[horizontal_tail]\narea = 1.0\nspan = 2.0\nposition = [-5.0, 0.0, 0.0]\n"
    text += "lift_curve_slope = 3.0\n"
    path = tmp_path / "goland_flying.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run(
        ["flutter", str(path), "--speeds", "120:150:4", "--n-modes", "4", "--json"], capsys
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["flutter_speed_m_s"] == pytest.approx(FLUTTER_SPEED_M_S, rel=0.03)
    omega = 2.0 * math.pi * summary["flutter_frequency_hz"]
    assert omega == pytest.approx(FLUTTER_FREQUENCY_RAD_S, rel=0.03)


def test_the_altitude_is_the_1976_standard_atmosphere_s(capsys) -> None:
    # U.S. Standard Atmosphere 1976, Table I: 0.19476 kg/m^3 at 15 km geometric altitude,
    # above the troposphere's 11 km.
    code, text, err = run(
        [
            "flutter",
            str(GOLAND_PATH),
            "--speeds",
            "20:40:2",
            "--n-modes",
            "2",
            "--altitude",
            "15000",
        ],
        capsys,
    )
    assert code == 0, err
    assert "rho 0.1948 kg/m^3" in text
