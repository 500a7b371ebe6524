"""`fusevib update`: an aircraft TOML updated from a generated GVT universal file."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.cli import main
from fusevib.gvt.fe_modes import wing_sensor_geometry
from fusevib.gvt.modeset import ModeSet
from fusevib.gvt.updating import parameter_values
from fusevib.io.aircraft_file import default_aircraft, parse_aircraft
from fusevib.io.uff import write_uff

from .gvt.test_updating import perturbed, simulated_test

EI, GJ, TOP = "wing.section.EI_flap", "wing.section.GJ", "supports.top_face_stiffness"


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def aircraft_text() -> str:
    """The default aircraft, 6 elements a wing, its solid section as explicit properties."""
    s = default_aircraft().wing.section
    return (
        "# GVT article, explicit section\n"
        "[wing]\n"
        "n_elements = 6   # coarse: a quick test\n\n"
        "[wing.section]\n"
        f"EI_flap = {s.EI_flap!r}   # N m^2\n"
        f"EI_chord = {s.EI_chord!r}\n"
        f"GJ = {s.GJ!r}   # N m^2: torsion\n"
        f"EA = {s.EA!r}\n"
        f"mass_per_length = {s.mass_per_length!r}\n"
        f"polar_inertia_per_length = {s.polar_inertia_per_length!r}\n\n"
        "[supports]\n"
        'kind = "elastic"\n'
        "top_face_stiffness = 32506.0   # N/m^3\n"
    )


@pytest.fixture(scope="module")
def gvt(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Path]:
    """Aircraft TOML, a test UFF (modes and nodes) of the perturbed aircraft, an axis-only one."""
    folder = tmp_path_factory.mktemp("gvt")
    aircraft = folder / "aircraft.toml"
    aircraft.write_text(aircraft_text())
    start = parse_aircraft(aircraft_text())
    truth = perturbed(start, {EI: 1.2, GJ: 0.8, TOP: 1.2})
    paths = []
    for name, chords, fuselage in (("edges", (-0.5, 0.5), True), ("axis", (0.0,), False)):
        geometry, labels = wing_sensor_geometry(
            start, chord_fractions=chords, fuselage_points=fuselage
        )
        test = simulated_test(truth, geometry, labels, seed=0)
        path = folder / f"{name}.uff"
        write_uff(
            path,
            modes=test,
            node_ids=geometry.node_ids,
            node_coordinates_m=geometry.coordinates_m,
        )
        paths.append(path)
    return aircraft, paths[0], paths[1]


def test_update_writes_the_recovered_parameters(
    tmp_path: Path, gvt: tuple[Path, Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    aircraft, edges, _ = gvt
    out = tmp_path / "updated.toml"
    args = ["update", str(aircraft), str(edges), "--parameters", f"{EI},{GJ},{TOP}"]
    code, stdout, stderr = run([*args, "--out", str(out), "--json"], capsys)
    assert code == 0, stderr
    summary = json.loads(stdout)
    assert summary["identifiable"] is True
    assert summary["verdict"] == "identifiable"
    truth = perturbed(parse_aircraft(aircraft_text()), {EI: 1.2, GJ: 0.8, TOP: 1.2})
    true_values = parameter_values(truth, [EI, GJ, TOP])
    updated = parse_aircraft(out.read_text())
    errors = parameter_values(updated, [EI, GJ, TOP]) / true_values - 1.0
    assert np.all(np.abs(errors) < 0.02), errors
    for row, value in zip(
        summary["parameters"], parameter_values(updated, [EI, GJ, TOP]), strict=True
    ):
        assert row["updated"] == value
        assert row["sigma_percent"] < 2.0
    # Every other line of the user's file kept, comments included.
    old, new = aircraft_text().splitlines(), out.read_text().splitlines()
    assert [a == b for a, b in zip(old, new, strict=True)].count(False) == 3
    assert "# N m^2: torsion" in out.read_text()
    rms_before = np.sqrt(np.mean([m["frequency_error_before"] ** 2 for m in summary["modes"]]))
    rms_after = np.sqrt(np.mean([m["frequency_error_after"] ** 2 for m in summary["modes"]]))
    assert rms_after < 0.02 < 0.05 < rms_before
    # An existing --out is kept without --force.
    code, _, stderr = run([*args, "--out", str(out)], capsys)
    assert code == 2
    assert "exists; pass --force to replace it" in stderr
    assert stderr.count("\n") == 1


def test_update_refuses_a_parameter_the_test_cannot_identify(
    tmp_path: Path, gvt: tuple[Path, Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    aircraft, _, axis = gvt
    out = tmp_path / "updated.toml"
    code, stdout, stderr = run(
        ["update", str(aircraft), str(axis), "--parameters", f"{EI},{GJ}", "--out", str(out)],
        capsys,
    )
    assert code == 1
    assert not out.exists()
    assert "not identifiable" in stdout
    assert stderr.startswith("fusevib: failed: not identifiable: wing.section.GJ hardly changes")
    assert stderr.endswith("; no file written\n")


def test_update_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, gvt: tuple[Path, Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    aircraft, edges, _ = gvt
    out = str(tmp_path / "u.toml")
    base = ["update", str(aircraft), str(edges), "--out", out, "--parameters"]
    code, _, stderr = run([*base, "wing.section.thickness"], capsys)
    assert code == 2
    assert stderr.startswith(
        "fusevib: error: --parameters: 'wing.section.thickness' is not a parameter of this "
        "aircraft file"
    )
    assert "expected one of wing.section.EI_flap, wing.section.EI_chord" in stderr
    assert stderr.count("\n") == 1
    # An FRF-only universal file: extract the modes first.
    frf = FrequencyResponse(
        frequencies_hz=np.linspace(1.0, 10.0, 8),
        H=np.ones((8, 1, 1), dtype=complex),
        output_names=("1011+z",),
        input_names=("1011+z",),
    )
    frf_path = tmp_path / "frf.uff"
    write_uff(frf_path, frf=frf)
    code, _, stderr = run(
        ["update", str(aircraft), str(frf_path), "--out", out, "--parameters", EI], capsys
    )
    assert code == 2
    assert "no mode shapes (data set 55); it holds FRFs: extract the modes first" in stderr
    garbage = tmp_path / "garbage.uff"
    garbage.write_text("not a universal file\n")
    code, _, stderr = run(
        ["update", str(aircraft), str(garbage), "--out", out, "--parameters", EI], capsys
    )
    assert code == 2
    assert stderr.startswith("fusevib: error: TEST: ")
    assert stderr.count("\n") == 1
    # Shapes like none of the model's: seeded random numbers at the sensors.
    start = parse_aircraft(aircraft_text())
    geometry, labels = wing_sensor_geometry(start)
    shapes = np.random.default_rng(3).standard_normal((len(labels), 3))
    noise = tmp_path / "noise.uff"
    random_modes = ModeSet(np.array([2.0, 6.0, 9.0]), np.full(3, 0.02), shapes, labels)
    write_uff(
        noise,
        modes=random_modes,
        node_ids=geometry.node_ids,
        node_coordinates_m=geometry.coordinates_m,
    )
    code, _, stderr = run([*base[:2], str(noise), *base[3:], EI], capsys)
    assert code == 2
    assert stderr.startswith("fusevib: error: TEST: no test mode pairs with a model mode at MAC")
    # A test with two modes (roll, 1st bending) for three parameters.
    few = tmp_path / "few.uff"
    write_uff(
        few,
        modes=simulated_test(start, geometry, labels, n_modes=4),
        node_ids=geometry.node_ids,
        node_coordinates_m=geometry.coordinates_m,
    )
    args = ["update", str(aircraft), str(few), "--out", out, "--parameters", f"{EI},{GJ},{TOP}"]
    code, _, stderr = run(args, capsys)
    assert code == 2
    assert "TEST: 2 test mode(s) pair with the model at MAC >= 0.6, fewer than the 3" in stderr
