"""Chapter 5: the 60-patch predictor validated under turbulence and a gust (issue 6's target)."""

import pytest

from fusevib.report.chapter5 import run_chapter5


@pytest.fixture(scope="module")
def chapter(tmp_path_factory: pytest.TempPathFactory) -> object:
    return run_chapter5(tmp_path_factory.mktemp("ch5"), quick=True)


def test_turbulence_validation_fits_at_least_90_percent_on_every_moved_dof(chapter: object) -> None:
    validation = chapter.metrics["validation"]  # type: ignore[attr-defined]
    turbulence = [v for v in validation if v["kind"] == "turbulence"]
    assert {v["case"] for v in turbulence} == {"light turbulence", "moderate turbulence"}
    for case in turbulence:
        fits = case["fit_percent"]
        assert set(fits) == {"x", "y", "z", "rx", "ry", "rz"}
        for dof in ("z", "rx", "ry"):
            assert fits[dof] > 90.0, (case["case"], dof, fits[dof])
        for dof in ("x", "y", "rz"):  # not moved by vertical gusts on the symmetric aircraft
            assert fits[dof] is None
    assert chapter.metrics["not_excited_max_abs"] < 1e-6  # type: ignore[attr-defined]


def test_gust_case(chapter: object) -> None:
    gust = next(v for v in chapter.metrics["validation"] if v["kind"] == "gust")  # type: ignore[attr-defined]
    assert gust["fit_percent"]["z"] > 95.0
    assert gust["fit_percent"]["rx"] is None  # a uniform gust does not roll the aircraft
