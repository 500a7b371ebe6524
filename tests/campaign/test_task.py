"""Tasks: pure functions of (spec, case); a case's flight is its aircraft, payload and layout."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

from fusevib.campaign.cases import Case, case_seeds, groups, iter_cases
from fusevib.campaign.spec import CampaignSpec, TaskKind
from fusevib.campaign.task import build_flight, fit_task, fly_case, fly_task, score_task


def _case(spec: CampaignSpec, **values: object) -> Case:
    return next(c for c in iter_cases(spec) if all(c.value(k) == v for k, v in values.items()))


def test_a_case_flies_its_payload_layout_and_seeds(tiny_spec: CampaignSpec) -> None:
    light = build_flight(tiny_spec, _case(tiny_spec, payload_kg=0.0, layout="uniform-2"))
    heavy = build_flight(tiny_spec, _case(tiny_spec, payload_kg=0.5, layout="uniform-3"))
    assert light.aircraft.point_masses == ()
    (mass,) = heavy.aircraft.point_masses
    assert (mass.mass, mass.position) == (0.5, (0.0, 0.0, 0.0))
    assert (light.patches.n_patches, heavy.patches.n_patches) == (2, 3)
    assert light.sensor_names == ("V_R1", "V_R2", "V_L1", "V_L2")
    assert (heavy.airspeed_m_s, heavy.altitude_m, heavy.n_modes) == (25.0, 100.0, 6)
    case = _case(tiny_spec, seed=2, payload_kg=0.5, layout="uniform-3")
    record = fly_case(tiny_spec, case)
    assert (record.attributes["seed"], record.attributes["noise_seed"]) == case_seeds(11, case)
    assert record.sensors.n_samples == 401  # 4 s every 10 ms, both ends


def test_fly_only_keeps_the_rms_of_the_record(tiny_spec: CampaignSpec) -> None:
    spec = dataclasses.replace(tiny_spec, task=TaskKind.FLY, train=())
    case = _case(spec, seed=2, payload_kg=0.0, layout="uniform-2")
    result = fly_task(spec, case)
    record = fly_case(spec, case)
    fuselage = record.fuselage.select(["z", "rx", "ry"]).values
    np.testing.assert_allclose(result.rms, np.sqrt(np.mean(fuselage**2, axis=0)), rtol=1e-14)
    assert result.sensor_rms_v == pytest.approx(
        float(np.sqrt(np.mean(record.sensors.values**2))), rel=1e-14
    )
    assert np.isnan(result.fit_percent).all()
    assert np.isnan(result.order)
    assert result.index == case.index


def test_fit_and_score_are_pure_and_picklable(tiny_spec: CampaignSpec) -> None:
    group = groups(tiny_spec)[0]
    fitted = fit_task(tiny_spec, group.train)
    assert fitted.predictor.order_ == 4
    assert fitted.predictor.lead_samples_ == 0
    (entry,) = fitted.train
    assert np.isnan(entry.fit_percent).all()
    assert (entry.rms > 0.0).all()
    case = group.score[-1]
    first = score_task(tiny_spec, case, fitted)
    second = score_task(tiny_spec, case, pickle.loads(pickle.dumps(fitted.predictor)))
    np.testing.assert_array_equal(first.fit_percent, second.fit_percent)
    np.testing.assert_array_equal(first.rms, second.rms)
    assert first.order == 4.0
    assert ((first.fit_percent > 0.0) & (first.fit_percent < 100.0)).all()
