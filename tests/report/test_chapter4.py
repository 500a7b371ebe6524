"""Chapter 4's studies: the reconstruction methods against closed-form and FE truths."""

from __future__ import annotations

from pathlib import Path

import pytest

from fusevib.report.chapter4 import (
    ACCURATE_TOLERANCE,
    CLAMP_TOLERANCE,
    CORRECTION_GAIN,
    correction_note,
    far_clamp_sentence,
    harmonic_note,
    run_chapter4,
)
from fusevib.report.chapter4_studies import DECAY_TOLERANCE, decay_caption
from fusevib.sensing.reconstruction import ThesisCorrection


@pytest.fixture(scope="module")
def chapter(tmp_path_factory: pytest.TempPathFactory) -> object:
    return run_chapter4(tmp_path_factory.mktemp("ch4"), quick=True)


def _error(chapter: object, case: str, patches: int, method: str) -> float:
    for row in chapter.metrics["convergence"]:  # type: ignore[attr-defined]
        if row["case"] == case and row["patches"] == patches:
            return float(row["error_relative"][method])
    raise AssertionError(f"no row for {case}, {patches} patches")


def test_curvature_method_is_within_one_percent_without_a_correction(chapter: object) -> None:
    for case, patches in (
        ("cantilever, tip load", 30),
        ("cantilever, uniform load", 30),
        ("clamped-clamped, mid-span load", 25),
    ):
        assert _error(chapter, case, patches, "curvature") < 1e-2
        # The thesis's Eq. 4.6 reads slope changes as slopes: tens of percent off.
        assert _error(chapter, case, patches, "thesis") > 0.4


def test_curvature_error_falls_at_second_order(chapter: object) -> None:
    for case in ("cantilever, tip load", "cantilever, uniform load"):
        ratio = _error(chapter, case, 10, "curvature") / _error(chapter, case, 20, "curvature")
        assert 3.5 < ratio < 4.5


def test_harmonic_admittance_and_298_hz_shape(chapter: object) -> None:
    harmonic = chapter.metrics["harmonic_cantilever"]  # type: ignore[attr-defined]
    # The stand-in cantilever has the textbook frequencies beta_n^2 sqrt(EI / m L^4) / 2 pi:
    # 14.98, 93.87, 262.8, 515.0 Hz for Euler-Bernoulli; Timoshenko shear lowers the higher ones.
    assert harmonic["natural_frequencies_below_800_hz"][0] == pytest.approx(14.98, rel=2e-3)
    assert harmonic["admittance_max_error_relative"] < 1e-2  # of the peak, across 0-800 Hz
    assert harmonic["shape_298_hz_max_error_relative"] < 5e-2
    assert harmonic["shape_298_hz_modal_method_max_error_relative"] < 1e-2
    assert harmonic["shape_298_hz_thesis_method_max_error_relative"] > 1.0


def test_fe_wing_and_the_high_pass(chapter: object, tmp_path: Path) -> None:
    errors = chapter.metrics["fe_wing_750n"]["max_error_relative"]  # type: ignore[attr-defined]
    assert errors["curvature"] < 1e-2
    assert errors["thesis"] > 0.4
    step = chapter.metrics["step_high_pass"]  # type: ignore[attr-defined]
    # First-order high-pass: the rebuilt deflection decays exactly as exp(-t / tau).
    assert step["decay_max_error_relative"] < 1e-12
    assert step["measured_after_4_tau_relative"] == pytest.approx(0.01831563888873418, rel=1e-3)
    names = [name for name, _, _ in chapter.figures]  # type: ignore[attr-defined]
    assert "ch4_harmonic_admittance.png" in names
    assert "ch4_step_high_pass.png" in names


def test_notes_quote_the_metrics(chapter: object) -> None:
    metrics, notes = chapter.metrics, chapter.notes  # type: ignore[attr-defined]
    wing, beam = metrics["wing_cantilever"], metrics["clamped_clamped_beam"]
    assert (
        f"its largest error is {100 * wing['thesis_method_max_error_relative']:.1f} % of the tip "
        f"deflection against {100 * wing['fusevib_max_error_relative']:.3f} %"
    ) in notes[0]
    assert (
        f"beam {100 * beam['thesis_method_max_error_relative']:.0f} % against "
        f"{100 * beam['fusevib_max_error_relative']:.2f} %"
    ) in notes[0]
    fe = metrics["fe_wing_750n"]["max_error_relative"]
    correction = next(n for n in notes if n.startswith("The thesis's correction factor"))
    # Thesis Appendix B: patches 17 to 30 get the slope of patch 16 or 17 added.
    assert "from patch 17 of 30 on, each slope gets the slope of patch 16 or 17 added" in correction
    assert f"leaves the largest error at {100 * fe['thesis_corrected']:.3g} %" in correction
    assert correction.endswith("the equation, not the sensor, is wrong.")
    harmonic = metrics["harmonic_cantilever"]
    shape = next(n for n in notes if n.startswith("Harmonic cantilever"))
    assert (
        f"shape within {100 * harmonic['shape_298_hz_max_error_relative']:.1f} % (coarse" in shape
    )
    assert "curvature of mode 3" in shape  # 298 Hz lies between the 3rd and 4th modes


def test_captions_follow_the_numbers(chapter: object) -> None:
    captions = {name: caption for name, caption, _ in chapter.figures}  # type: ignore[attr-defined]
    # The thesis method's clamped-clamped curve is antisymmetric: a slope at the far clamp.
    assert "does not meet the far clamp's zero slope" in captions["ch4_clamped_clamped_beam.png"]
    assert captions["ch4_step_high_pass.png"].endswith("which decays as exp(-t / tau).")


def test_correction_note_wording_follows_its_thresholds() -> None:
    helps = correction_note(ThesisCorrection(), 0.45, 0.45 * (1 - 2 * CORRECTION_GAIN), 1e-4)
    assert "brings the largest error from 45 % down to 36 %" in helps
    stays = correction_note(ThesisCorrection(), 0.45, 0.45 * (1 - 0.5 * CORRECTION_GAIN), 1e-4)
    assert "leaves the largest error at 42.8 % (45 % without it)" in stays
    assert stays.endswith("the equation, not the sensor, is wrong.")
    inaccurate = correction_note(ThesisCorrection(), 0.45, 0.44, 2 * ACCURATE_TOLERANCE)
    assert inaccurate.endswith("without it).")


def test_far_clamp_and_coarse_shape_wording_follow_their_thresholds() -> None:
    assert far_clamp_sentence(0.02 + 0.5 * CLAMP_TOLERANCE, 0.02).endswith("meets the far clamp.")
    missed = far_clamp_sentence(-0.36, 0.018)
    assert "its deflection changes by 36 % of the largest, the closed form's by 1.8 %" in missed
    harmonic = {
        "admittance_max_error_relative": 0.001,
        "shape_298_hz_max_error_relative": 0.5 * ACCURATE_TOLERANCE,
        "shape_298_hz_modal_method_max_error_relative": 0.001,
        "shape_298_hz_thesis_method_max_error_relative": 2.0,
        "natural_frequencies_below_800_hz": [15.0, 94.0, 263.0, 515.0],
    }
    assert "coarse" not in harmonic_note(harmonic)
    harmonic["shape_298_hz_max_error_relative"] = 2 * ACCURATE_TOLERANCE
    assert "(coarse: " in harmonic_note(harmonic)
    assert decay_caption(30, 0.5 * DECAY_TOLERANCE).endswith("which decays as exp(-t / tau).")
    assert "departs from exp(-t / tau)" in decay_caption(30, 2 * DECAY_TOLERANCE)
