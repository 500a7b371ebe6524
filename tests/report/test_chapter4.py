"""Chapter 4's studies: the reconstruction methods against closed-form and FE truths."""

from __future__ import annotations

from pathlib import Path

import pytest

from fusevib.report.chapter4 import run_chapter4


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
