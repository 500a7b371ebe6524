"""CAMPAIGN.toml: parsed into a frozen spec; every mistake named by file, line and key."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from fusevib.campaign.example import EXAMPLE_TOML, example_campaign
from fusevib.campaign.spec import CampaignSpec, TaskKind
from fusevib.campaign.spec_file import parse_campaign, read_campaign
from fusevib.core.exceptions import ValidationError
from fusevib.io.aircraft_file import default_aircraft
from fusevib.loads.turbulence import Severity

from .conftest import AIRCRAFT_TOML, write_campaign


def test_the_tiny_campaign_is_read(tiny_spec: CampaignSpec) -> None:
    assert tiny_spec.task is TaskKind.FIT_AND_SCORE
    assert tiny_spec.seed == 11
    assert tiny_spec.aircraft.wing.n_elements == 6
    assert tiny_spec.aircraft_source == "aircraft.toml"
    assert (tiny_spec.n_modes, tiny_spec.duration_s, tiny_spec.dt_s) == (6, 4.0, 0.01)
    assert tiny_spec.sweep.shape == (2, 1, 1, 1, 2, 2, 1, 1)
    assert tiny_spec.sweep.severity == (Severity.MODERATE,)
    assert tiny_spec.sweep.values("layout") == ("uniform-2", "uniform-3")
    three = tiny_spec.sweep.layout[1]
    assert three.n_patches == 3
    semi_span = tiny_spec.aircraft.wing.semi_span
    assert three.x_end[-1] == semi_span
    assert three.x_start[1] == pytest.approx(semi_span / 3.0, rel=1e-15)
    assert tiny_spec.train == (("seed", (1,)), ("payload_kg", (0.0,)))
    assert tiny_spec.dofs == ("z", "rx", "ry")
    assert tiny_spec.predictor.horizon == 8
    assert tiny_spec.chain.time_constant_s == 10.0
    assert tiny_spec.chain.snr_db == 40.0


def test_the_spec_is_its_canonical_json(tiny_spec: CampaignSpec, tmp_path: Path) -> None:
    again = read_campaign(write_campaign(tmp_path))
    assert again.to_json() == tiny_spec.to_json()
    assert again.digest == tiny_spec.digest
    assert hash(again) == hash(tiny_spec)  # frozen and hashable
    (tmp_path / "aircraft.toml").write_text(AIRCRAFT_TOML + "chord = 0.6\n")
    changed = read_campaign(tmp_path / "campaign.toml")
    assert changed.to_json() != tiny_spec.to_json()  # the aircraft is part of the spec


def test_defaults_and_the_example() -> None:
    spec = parse_campaign("")
    assert spec.task is TaskKind.FLY
    assert spec.aircraft == default_aircraft()
    assert spec.n_cases == 1
    assert spec.sweep.values("layout") == ("uniform-30",)
    example = example_campaign()
    assert example.n_cases == 4 * 3 * 3 * 3
    assert parse_campaign(EXAMPLE_TOML, source="x").to_json() == example.to_json()


def test_auto_order_is_zero_on_the_axis() -> None:
    spec = parse_campaign('[sweep]\norder = ["auto", 6]\n')
    assert spec.sweep.order == (0, 6)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[sweep]\nbad = 1\n", r"campaign.toml, line 2: sweep.bad: unknown key; expected one of"),
        ("[oops]\n", r"campaign.toml, line 1: oops: unknown table"),
        ('[campaign]\ntask = "fit"\n', r"line 2: campaign.task: expected one of \"fly\""),
        ("[campaign]\nseed = -1\n", r"campaign.seed: expected an integer >= 0, got -1"),
        ("[sweep]\nairspeed_m_s = [25.0, -1.0]\n", r"sweep.airspeed_m_s: expected a positive"),
        ("[sweep]\nseed = [1, 1]\n", r"sweep.seed: repeated value 1"),
        ("[sweep]\nseed = []\n", r"sweep.seed: expected a non-empty list, got \[\]"),
        ('[sweep]\nseverity = ["calm"]\n', r"sweep.severity: expected one of \"light\""),
        ("[sweep]\npatches = [0]\n", r"sweep.patches: expected an integer >= 1, got 0"),
        ('[sweep]\npatches = ["missing.toml"]\n', r"sweep.patches: .*missing.toml"),
        ("[flight]\ndt_s = 30.0\n", r"flight.dt_s: expected at most duration_s \(20 s\)"),
        ('[predictor]\noutputs = ["q"]\n', r"predictor.outputs: expected a list of distinct"),
        ('[campaign]\ntask = "fit-and-score"\n', r"needs a \[train\] table"),
        (
            '[campaign]\ntask = "fit-and-score"\n[sweep]\nseed = [1, 2]\n[train]\nseed = [3]\n',
            r"line 6: train.seed: expected values of sweep.seed \[1, 2\], got 3",
        ),
        (
            '[campaign]\ntask = "fit-and-score"\n[sweep]\nseed = [1, 2]\n[train]\nseed = [1, 2]\n',
            r"every case would be a training case",
        ),
        ("[train]\nseed = [1]\n", r"only task 'fit-and-score' trains"),
        ('[campaign]\ntask = "score"\n', r"task 'score' needs predictor.file"),
        ("[chain]\nbits = 12\n", r"chain.bits: needs chain.full_scale_v"),
        ("[sweep]\nseed = [1\n", r"campaign.toml: "),
    ],
)
def test_mistakes_are_named(text: str, message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        parse_campaign(text)


def test_a_score_campaign_reads_its_predictor(tmp_path: Path, tiny_spec: CampaignSpec) -> None:
    from fusevib.campaign.cases import groups
    from fusevib.campaign.task import fit_task

    fitted = fit_task(tiny_spec, groups(tiny_spec)[1].train).predictor  # 3 patches per wing
    fitted.save(tmp_path / "p.json")
    write_campaign(tmp_path)
    text = (
        '[campaign]\ntask = "score"\n[aircraft]\nfile = "aircraft.toml"\n'
        '[predictor]\nfile = "p.json"\n[sweep]\npatches = [%s]\n'
    )
    spec = parse_campaign(text % "3", base_dir=tmp_path)
    assert spec.sweep.order == (4,)
    assert spec.predictor.file == str((tmp_path / "p.json").resolve())
    assert spec.dofs == ("z", "rx", "ry")
    with pytest.raises(ValidationError, match=r"sweep.patches: expected layouts of 3 patches"):
        parse_campaign(text % "2", base_dir=tmp_path)
    moved = dataclasses.replace(spec, predictor=dataclasses.replace(spec.predictor, file="x"))
    assert moved.to_json() != spec.to_json()
