"""Chapter 3's FE aircraft cases and the identified 10-force model."""

from pathlib import Path

import pytest

from fusevib.report.chapter3 import run_chapter3


@pytest.fixture(scope="module")
def chapter(tmp_path_factory: pytest.TempPathFactory) -> object:
    return run_chapter3(tmp_path_factory.mktemp("ch3"), quick=True)


def test_vertical_loads_move_only_heave_roll_and_pitch(chapter: object) -> None:
    metrics = chapter.metrics  # type: ignore[attr-defined]
    assert metrics["identification"]["not_excited_max_abs"] < 1e-9
    steady = metrics["steady_state_step"]
    assert steady["F.uz"] < 0.0  # -10 N and -20 N push the aircraft down
    assert steady["F.rx"] != 0.0  # unequal wing loads roll it


def test_identified_model_validates_on_the_thesis_cases(chapter: object) -> None:
    fits = chapter.metrics["identification"]["fit_percent"]  # type: ignore[attr-defined]
    for case in ("validation step -6 N / -12 N", "validation sine -6 N, 10 Hz"):
        assert min(fits[case].values()) > 90.0, (case, fits[case])
    # Equal loads on both wings do not roll the aircraft: no fit is claimed for rx there.
    assert "rx" not in fits["validation sine -6 N, 10 Hz"]


def test_figures_are_written(chapter: object, tmp_path: Path) -> None:
    names = [name for name, _, _ in chapter.figures]  # type: ignore[attr-defined]
    assert names == [
        "ch3_mode_shapes.png",
        "ch3_step.png",
        "ch3_sine.png",
        "ch3_frf.png",
        "ch3_identified.png",
    ]
