"""Chapter 3's FE aircraft cases and the identified 10-force model."""

from pathlib import Path

import pytest

from fusevib.report.chapter3 import ROUND_OFF, not_excited_note, run_chapter3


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


def test_notes_quote_the_metrics(chapter: object) -> None:
    metrics = chapter.metrics["identification"]  # type: ignore[attr-defined]
    first, second = chapter.notes  # type: ignore[attr-defined]
    assert f"at zero (largest value {metrics['not_excited_max_abs']:.1e})" in first
    for case in ("validation step -6 N / -12 N", "validation sine -6 N, 10 Hz"):
        fits = ", ".join(f"{k} {v:.2f} %" for k, v in metrics["fit_percent"][case].items())
        assert f"{case}: {fits}" in second
    # Thesis Ch. 3: five load points per wing, so ten force inputs.
    assert "with 5 points per wing" in second
    assert "a 10-input model" in second


def test_not_excited_wording_follows_the_round_off_threshold() -> None:
    excited = 1e-3
    assert "at zero" in not_excited_note(0.5 * ROUND_OFF * excited, excited)
    moved = not_excited_note(1e-6, excited)
    assert "move the fuselage fore-aft, sideways or in yaw by up to 1.0e-06" in moved
    assert "(1.0e-03 of the heave, roll and pitch)" in moved
