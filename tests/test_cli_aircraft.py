"""`fusevib modal|simulate|frf AIRCRAFT.toml`: the FE aircraft from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main


@pytest.fixture
def aircraft_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    target = tmp_path / "aircraft.toml"
    assert main(["init", "aircraft", "--out", str(target)]) == 0
    capsys.readouterr()
    return target


def _csv(path: Path) -> tuple[list[str], np.ndarray]:
    header = path.read_text().splitlines()[0].split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1)


def test_init_aircraft_writes_a_file_that_reads_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fusevib.io.aircraft_file import default_aircraft, read_aircraft

    target = tmp_path / "aircraft.toml"
    assert main(["init", "aircraft", "--out", str(target)]) == 0
    assert read_aircraft(target) == default_aircraft()
    text = target.read_text()
    for line in text.splitlines():
        if "=" in line and not line.lstrip().startswith("#"):
            assert "#" in line, f"key without a comment: {line}"
    assert main(["init", "aircraft", "--out", str(target)]) == 2  # never overwrites
    assert "exists" in capsys.readouterr().err


def test_modal_json_has_the_preset_keys_and_descriptions(
    aircraft_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["modal", str(aircraft_file), "--n-modes", "6", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert main(["modal", "--preset", "thesis-3dof", "--json"]) == 0
    preset = json.loads(capsys.readouterr().out)
    shared = {"dof_labels", "dof_units", "natural_frequencies_hz", "damping_ratios", "mode_shapes"}
    assert shared <= preset.keys()
    assert shared <= payload.keys()
    assert payload["supports"] == "elastic"
    assert len(payload["mode_descriptions"]) == 6
    assert np.shape(payload["mode_shapes"]) == (payload["n_dof"], 6)
    # The foundation acts normal to the fuselage faces: fore-aft motion is unrestrained.
    assert payload["mode_descriptions"][0] == "rigid-body fore-aft (x)"
    assert payload["damping_ratios"][0] == 0.0  # no ratio for a rigid-body mode
    assert main(["modal", str(aircraft_file), "--n-modes", "0"]) == 2


def test_simulate_a_thesis_case_and_a_force_file(
    aircraft_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "step.csv"
    args = ["simulate", str(aircraft_file), "--load", "validation-step", "--duration", "1.0"]
    assert main([*args, "--dt", "0.001", "--out", str(out)]) == 0
    header, data = _csv(out)
    assert header[:7] == ["time", "F.ux", "F.uy", "F.uz", "F.rx", "F.ry", "F.rz"]
    assert header[7:] == [f"{s}{k}.uz" for s in "RL" for k in (6, 12, 18, 24, 30)]
    assert data.shape == (1001, 17)
    # Forces down (-6 N right, -12 N left): the aircraft sinks and rolls to the left.
    assert data[-1, header.index("F.uz")] < 0.0
    assert data[-1, header.index("F.rx")] > 0.0  # about x forward: left wing down
    assert data[-1, header.index("L30.uz")] < data[-1, header.index("R30.uz")]
    # The same forces given as a file give the same response (first-order hold of a constant).
    forces = tmp_path / "forces.csv"
    names = [f"F_{s}{k}" for s in "RL" for k in (6, 12, 18, 24, 30)]
    values = np.column_stack([data[:, 0], np.tile([-6.0] * 5 + [-12.0] * 5, (data.shape[0], 1))])
    np.savetxt(forces, values, delimiter=",", header=",".join(["time", *names]), comments="")
    again = tmp_path / "again.csv"
    assert main(["simulate", str(aircraft_file), "--forces", str(forces), "--out", str(again)]) == 0
    assert np.allclose(_csv(again)[1], data, rtol=1e-9, atol=1e-15)
    capsys.readouterr()
    bad = tmp_path / "bad.csv"
    np.savetxt(bad, values[:, :3], delimiter=",", header="time,F_R6,F_R12", comments="")
    assert main(["simulate", str(aircraft_file), "--forces", str(bad), "--out", str(again)]) == 2
    assert "missing F_R18" in capsys.readouterr().err


def test_frf_on_both_wings_matches_the_static_response(aircraft_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "frf.csv"
    assert (
        main(
            [
                "frf",
                str(aircraft_file),
                "--fmin",
                "0",
                "--fmax",
                "40",
                "--n",
                "81",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    header, data = _csv(out)
    assert data.shape == (81, len(header))
    heave = data[:, header.index("F.uz/F_right_wing_mag")]
    # At 0 Hz: 1 N on one wing of a 14 kg aircraft on the foundation's heave spring.
    from fusevib.io.aircraft_file import default_aircraft

    config = default_aircraft()
    k_z = config.supports.face_springs(config.fuselage)["z"]
    # The wings bend too, but the fuselage's static heave is the spring's: F / k_z.
    assert heave[0] == pytest.approx(1.0 / k_z, rel=1e-3)
    assert np.argmax(heave) > 0  # a resonance above 0 Hz
