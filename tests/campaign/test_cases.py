"""Cases: the product of the axes, seeds from the campaign seed and the coordinates.

Truth for the seeds: the documented recipe computed here independently (hashlib's SHA-256 of
the canonical JSON of the flight coordinates, numpy's SeedSequence).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from pathlib import Path

import numpy as np

from fusevib.campaign.cases import case_seeds, groups, is_training, iter_cases
from fusevib.campaign.spec import AXES, CampaignSpec
from fusevib.campaign.spec_file import parse_campaign

from .conftest import AIRCRAFT_TOML, CAMPAIGN_TOML


def _reference_seeds(campaign_seed: int, coordinates: dict[str, object]) -> tuple[int, int]:
    text = json.dumps(coordinates, sort_keys=True)
    digest = hashlib.sha256(text.encode("utf-8")).digest()
    words = [int.from_bytes(digest[4 * k : 4 * k + 4], "little") for k in range(8)]
    state = np.random.SeedSequence([campaign_seed, *words]).generate_state(2, dtype=np.uint32)
    return int(state[0]) >> 1, int(state[1]) >> 1


def test_the_cases_are_the_product_of_the_axes_in_c_order(tiny_spec: CampaignSpec) -> None:
    cases = list(iter_cases(tiny_spec))
    assert len(cases) == tiny_spec.n_cases == math.prod(tiny_spec.sweep.shape) == 8
    assert [c.index for c in cases] == sorted(c.index for c in cases)
    assert len({c.index for c in cases}) == 8
    assert cases[0].value("layout") == "uniform-2"
    assert cases[1].value("layout") == "uniform-3"  # the layout axis varies fastest here
    assert cases[-1].coordinates()["seed"] == 2


def test_seeds_follow_the_documented_recipe(tiny_spec: CampaignSpec) -> None:
    for case in iter_cases(tiny_spec):
        coordinates = {
            "seed": case.value("seed"),
            "severity": case.value("severity"),
            "airspeed_m_s": case.value("airspeed_m_s"),
            "altitude_m": case.value("altitude_m"),
            "payload_kg": case.value("payload_kg"),
        }
        assert case_seeds(11, case) == _reference_seeds(11, coordinates)


def test_seeds_do_not_depend_on_the_order_of_cases_or_values(tmp_path: Path) -> None:
    (tmp_path / "aircraft.toml").write_text(AIRCRAFT_TOML)
    forward = parse_campaign(CAMPAIGN_TOML, base_dir=tmp_path)
    text = CAMPAIGN_TOML.replace("seed = [1, 2]\n", "seed = [2, 1]\n").replace(
        "payload_kg = [0.0, 0.5]\n", "payload_kg = [0.5, 0.0]\n"
    )
    backward = parse_campaign(text, base_dir=tmp_path)
    assert backward.sweep.seed == (2, 1)

    def by_coordinates(spec: CampaignSpec) -> dict[tuple[object, ...], tuple[int, int]]:
        return {c.values: case_seeds(spec.seed, c) for c in iter_cases(spec)}

    assert by_coordinates(forward) == by_coordinates(backward)
    assert [c.index for c in iter_cases(backward)] == [c.index for c in iter_cases(forward)]


def test_layouts_and_predictor_settings_share_the_air_conditions_do_not(
    tiny_spec: CampaignSpec,
) -> None:
    seeds: dict[tuple[object, ...], set[tuple[int, int]]] = {}
    for case in iter_cases(tiny_spec):
        key = (case.value("seed"), case.value("payload_kg"))
        seeds.setdefault(key, set()).add(case_seeds(tiny_spec.seed, case))
    assert all(len(s) == 1 for s in seeds.values())  # both layouts fly the same air
    distinct = {next(iter(s)) for s in seeds.values()}
    assert len(distinct) == len(seeds) == 4  # each condition its own
    other = dataclasses.replace(tiny_spec, seed=12)
    case = next(iter_cases(tiny_spec))
    assert case_seeds(12, case) != case_seeds(11, case)
    assert case_seeds(other.seed, case) == case_seeds(12, case)


def test_groups_hold_the_training_cases_and_the_rest(tiny_spec: CampaignSpec) -> None:
    found = groups(tiny_spec)
    assert [g.coordinates["layout"] for g in found] == ["uniform-2", "uniform-3"]
    assert set(found[0].coordinates) == set(AXES) - {"seed", "payload_kg"}
    for group in found:
        assert len(group.train) == 1
        assert len(group.score) == 3
        (train,) = group.train
        assert (train.value("seed"), train.value("payload_kg")) == (1, 0.0)
        assert is_training(tiny_spec, train)
        assert not any(is_training(tiny_spec, c) for c in group.score)
        assert all(c.value("layout") == group.coordinates["layout"] for c in group.score)
    assert found[0].key != found[1].key
    assert [g.key for g in groups(tiny_spec)] == [g.key for g in found]  # stable
