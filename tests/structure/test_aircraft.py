"""The aircraft TOML: defaults from the thesis, and errors that name the file, line and key."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main
from fusevib.core.exceptions import ValidationError
from fusevib.structure.aircraft import (
    DEFAULT_TOML,
    SectionProperties,
    SupportKind,
    default_aircraft,
    parse_aircraft,
    read_aircraft,
)


def test_defaults_are_the_thesis_uav() -> None:
    aircraft = default_aircraft()
    assert aircraft.wing.chord == 0.65  # Table 5
    assert aircraft.fuselage.length == 3.048  # Table 5
    assert aircraft.fuselage.width == 0.323
    assert aircraft.fuselage.mass == 10.0  # Table 1
    # The default section's density gives the 2 kg wing of Table 1 over the semi-span.
    assert aircraft.wing.section.mass_per_length * aircraft.wing.semi_span == pytest.approx(
        2.0, rel=1e-4
    )
    assert aircraft.supports.kind is SupportKind.ELASTIC
    assert aircraft.supports.top_face_stiffness == 32506.0  # thesis Ch. 3
    assert aircraft.supports.side_face_stiffness == 29818.0


def test_solid_section_formulas() -> None:
    s = SectionProperties.solid(chord=0.5, thickness=0.01, E=70e9, nu=0.33, rho=2700.0)
    assert s.EI_flap == pytest.approx(70e9 * 0.5 * 0.01**3 / 12)
    assert s.EI_chord == pytest.approx(70e9 * 0.01 * 0.5**3 / 12)
    torsion = s.GJ  # G J with J = c t^3 / 3 (1 - 0.63 t / c), G = E / (2 (1 + nu))
    assert torsion == pytest.approx(70e9 / 2.66 * 0.5 * 0.01**3 / 3 * (1 - 0.63 * 0.02))
    assert s.mass_per_length == pytest.approx(2700 * 0.005)


def test_foundation_springs_by_face_area() -> None:
    aircraft = default_aircraft()
    springs = aircraft.supports.face_springs(aircraft.fuselage)
    assert springs["z"] == pytest.approx(32506.0 * 3.048 * 0.323)
    assert springs["y"] == pytest.approx(29818.0 * 3.048 * 0.323)
    assert springs["ry"] == pytest.approx(32506.0 * 0.323 * 3.048**3 / 12)


def test_explicit_section_and_partial_files() -> None:
    text = """
[wing]
semi_span = 1.2
[wing.section]
EI_flap = 1000.0
EI_chord = 50000.0
GJ = 800.0
EA = 1e7
mass_per_length = 1.5
polar_inertia_per_length = 0.05
[supports]
kind = "free"
"""
    aircraft = parse_aircraft(text)
    assert aircraft.wing.semi_span == 1.2
    assert aircraft.wing.section.EI_flap == 1000.0
    assert aircraft.supports.kind is SupportKind.FREE
    assert aircraft.fuselage.mass == 10.0  # not given: default
    assert math.isclose(aircraft.damping_ratio, 0.05)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("semi_span = 1.651", "semi_span = -1.0"),
            r"line 4: wing\.semi_span: expected a positive number \(m\)",
        ),
        (
            ("chord = 0.65", "chord = 'wide'"),
            r"line 5: wing\.chord: expected a number \(m\), got 'wide'",
        ),
        (
            ("n_elements = 30", "n_elements = 30\nspan_ratio = 2"),
            r"line 7: wing\.span_ratio: unknown key",
        ),
        (
            ('kind = "elastic"', 'kind = "springy"'),
            r"supports\.kind: expected \"fixed\", \"elastic\" or \"free\"",
        ),
        (
            ("thickness = 0.0206961", "thickness = 0.0206961\nGJ = 5.0"),
            r"give either a solid section",
        ),
        (("E = 2.0e9", "E_modulus = 2.0e9"), r"wing\.section\.material\.E_modulus: unknown key"),
        (("semi_span = 1.651", "semi_span = "), r"aircraft\.toml: Invalid value \(at line 4"),
    ],
)
def test_errors_name_the_file_line_and_key(change: tuple[str, str], message: str) -> None:
    text = DEFAULT_TOML.replace(*change)
    with pytest.raises(ValidationError, match=message):
        parse_aircraft(text, source="aircraft.toml")


def test_init_aircraft_writes_a_file_that_reads_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "aircraft.toml"
    assert main(["init", "aircraft", "--out", str(target)]) == 0
    assert read_aircraft(target) == default_aircraft()
    text = target.read_text()
    for line in text.splitlines():
        if "=" in line and not line.lstrip().startswith("#"):
            assert "#" in line, f"key without a comment: {line}"
    assert main(["init", "aircraft", "--out", str(target)]) == 2  # never overwrites
    assert "exists" in capsys.readouterr().err


def test_damping_is_modal_or_rayleigh_not_both() -> None:
    from fusevib.structure.aircraft import parse_aircraft

    both = "[damping]\nmodal_ratio = 0.05\nrayleigh_alpha = 0.5\nrayleigh_beta = 1e-4\n"
    with pytest.raises(ValidationError, match=r"either modal_ratio or rayleigh_alpha"):
        parse_aircraft(both, source="a.toml")
    half = "[damping]\nrayleigh_alpha = 0.5\n"
    with pytest.raises(
        ValidationError, match=r"a.toml, line 1: damping: missing key 'rayleigh_beta'"
    ):
        parse_aircraft(half, source="a.toml")
    config = parse_aircraft("[damping]\nrayleigh_alpha = 0.5\nrayleigh_beta = 1e-4\n")
    omega = np.array([0.0, 10.0])
    # 2 zeta omega = alpha + beta omega^2: the rigid-body mode gets alpha.
    assert np.allclose(config.modal_damping(omega), [0.5, 0.5 + 1e-2])
