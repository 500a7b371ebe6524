"""The report's GVT section (quick mode): hammer FRF, beam modes, updating; computed notes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from fusevib.io.frf_file import read_frf
from fusevib.report.chapter_result import ChapterResult
from fusevib.report.gvt import GOOD_COHERENCE, GVT_DATA, notes, run_gvt

DATA = GVT_DATA


@pytest.fixture(scope="module")
def section(tmp_path_factory: pytest.TempPathFactory) -> tuple[ChapterResult, Path]:
    folder = tmp_path_factory.mktemp("gvt")
    result = run_gvt(
        folder,
        hits_path=DATA / "impact_hits.npz",
        beam_path=DATA / "beam_frf.uff",
        quick=True,
    )
    return result, folder


def test_figures_are_written(section: tuple[ChapterResult, Path]) -> None:
    result, folder = section
    names = [name for name, _, _ in result.figures]
    assert names == ["gvt_hammer_frf.png", "gvt_stabilisation.png", "gvt_updating.png"]
    for name in names:
        assert (folder / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_hammer_coherence_matches_an_independent_computation(
    section: tuple[ChapterResult, Path],
) -> None:
    """Coherence |sum X* Y|^2 / (sum |X|^2 sum |Y|^2) over the hits, windows written out."""
    with np.load(DATA / "impact_hits.npz") as data:
        force, response = data["force"], data["response"]
    n = force.shape[1]
    w_force = np.zeros(n)
    w_force[: int(0.01 * n)] = 1.0
    w_exp = np.exp(np.log(0.01) * np.arange(n) / (n - 1))
    X = np.fft.rfft(force * w_force, axis=1)
    Y = np.fft.rfft(response * w_exp, axis=1)
    gamma2 = np.abs(np.sum(X.conj() * Y, 0)) ** 2 / (
        np.sum(np.abs(X) ** 2, 0) * np.sum(np.abs(Y) ** 2, 0)
    )
    f = np.fft.rfftfreq(n, 1.0 / 25600.0)
    hammer = section[0].metrics["hammer"]
    assert hammer["n_averages"] == 5
    assert hammer["band_hz"] == [1.0, 12800.0]
    assert hammer["first_below_hz"] == f[1:][gamma2[1:] < GOOD_COHERENCE][0]
    assert hammer["fraction_good"] == pytest.approx(np.mean(gamma2[1:] >= GOOD_COHERENCE), abs=0)
    assert hammer["mean_coherence"] == pytest.approx(gamma2[1:].mean(), rel=1e-9)
    # For one input H2 / H1 = 1 / coherence.
    assert hammer["max_h2_over_h1"] == pytest.approx(1 / gamma2[1:].min(), rel=1e-9)


def test_beam_modes_sit_on_the_frf_peaks(section: tuple[ChapterResult, Path]) -> None:
    frf = read_frf(DATA / "beam_frf.uff")
    f = np.asarray(frf.frequencies_hz)
    total = np.abs(np.asarray(frf.H)).sum(axis=(1, 2))
    band = (f >= 10.0) & (f <= 1000.0)
    peaks, _ = scipy.signal.find_peaks(total[band], prominence=0.1 * total[band].max() / 100)
    picked = f[band][peaks]
    found = section[0].metrics["beam"]["natural_frequencies_hz"]
    assert len(found) == 6
    for value in found:
        assert np.min(np.abs(picked - value)) <= 1.0  # the FRF's 1 Hz resolution


def test_updating_recovers_the_parameters_and_flags_torsion(
    section: tuple[ChapterResult, Path],
) -> None:
    upd = section[0].metrics["updating"]
    errors = np.array(upd["updated"]) / np.array(upd["true"]) - 1.0
    np.testing.assert_allclose(100 * errors, upd["error_percent"], rtol=1e-12)
    assert np.all(np.abs(errors) < 0.02)
    assert upd["verdict"] == "identifiable"
    assert upd["rms_frequency_error_after"] < upd["rms_frequency_error_before"] / 5
    axis = upd["elastic_axis_only"]
    assert axis["identifiable"] == [True, False]
    assert axis["singular_values"][1] < 1e-3
    assert axis["verdict"].startswith("not identifiable: wing.section.GJ")


def test_notes_quote_the_metrics(section: tuple[ChapterResult, Path]) -> None:
    result = section[0]
    assert result.notes == notes(result.metrics)
    upd = result.metrics["updating"]
    assert f"EI_flap +20 % recovered to {upd['error_percent'][0]:+.2f} %" in result.notes[2]
    hammer = result.metrics["hammer"]
    assert f"first falls below at {hammer['first_below_hz']:g} Hz" in result.notes[0]
    assert "the updating returns no value for it" in result.notes[3]
    # Coherence never below the level: no drop quoted.
    metrics = {**result.metrics, "hammer": {**hammer, "first_below_hz": None}}
    assert "first falls below" not in notes(metrics)[0]
    assert hammer["h_at_first_below_over_median"] < 0.1
    assert "(an anti-resonance: little response above the noise)" in result.notes[0]
