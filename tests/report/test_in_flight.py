"""The "In flight" chapter (quick run): its must-show, its CSVs and its prose against its results."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from fusevib.report import in_flight
from fusevib.report.reproduce import CHAPTERS

DOFS = ("x", "y", "z", "rx", "ry", "rz")


@pytest.fixture(scope="module")
def chapter(tmp_path_factory: pytest.TempPathFactory):
    figures = tmp_path_factory.mktemp("in_flight")
    return figures, in_flight.run_in_flight(figures, quick=True)


def _csv(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    return rows[0], np.array(rows[1:], dtype=float)


def test_registered_in_the_report() -> None:
    keys = [c.key for c in CHAPTERS]
    assert "in_flight" in keys
    assert next(c for c in CHAPTERS if c.key == "in_flight").run is in_flight.run_in_flight


def test_every_dof_moves_and_is_predicted_to_the_target(chapter) -> None:
    _, result = chapter
    metrics = result.metrics
    gust = metrics["gust_response"]
    for severity, rms in gust["rms"].items():
        for group in (DOFS[:3], DOFS[3:]):
            largest = max(rms[d] for d in group)
            for d in group:
                assert gust["rms_relative_to_largest"][severity][d] == pytest.approx(
                    rms[d] / largest, rel=1e-12
                )
                assert rms[d] / largest > 0.01  # every DOF moves
    rows = metrics["validation"]
    assert {row["case"].split(" turbulence")[0] for row in rows} == {"light", "moderate"}
    for row in rows:
        assert row["kind"] == "turbulence"
        assert row["configuration"] == "flight"
        assert set(row["fit_percent"]) == set(DOFS)
        assert all(math.isfinite(v) for v in row["fit_percent"].values())
        # the must-show of issue 18: every DOF of every record not trained on, with noise
        assert min(row["fit_percent"].values()) >= in_flight.TARGET_FIT_PERCENT
        fits = metrics["predictor"]["fit_percent"][in_flight.CHOSEN_SET][row["case"]]
        assert row["fit_percent"] == fits
    assert metrics["predictor"]["chosen_meets_target"] is True
    # 30 flap patches per wing, a leading- and a trailing-edge patch at each chordwise
    # station of each wing, a gauge on each of the two tails, six IMU channels (three gyros)
    chord = 2 * 2 * (len(in_flight.CHORDWISE_SPAN_M) - 1)
    assert metrics["predictor"]["sensor_sets"] == {
        "flap": 60,
        "flap+chordwise": 60 + chord,
        "flap+chordwise+tails": 62 + chord,
        "flap+chordwise+tails+gyros": 65 + chord,
        "imu": 6,
        "flap+chordwise+tails+imu": 68 + chord,
    }


def test_every_figure_has_its_csv_and_the_csv_is_the_result(chapter) -> None:
    figures, result = chapter
    metrics = result.metrics
    for name, _, _ in result.figures:
        assert (figures / name.replace(".png", ".csv")).is_file()
    header, fits = _csv(figures / "in_flight_fits.csv")
    worst = metrics["predictor"]["worst_fit_percent"]
    assert header[1:] == [f"{n.replace('+', '_')}_worst_fit_percent" for n in worst]
    for j, name in enumerate(worst, start=1):
        np.testing.assert_array_equal(fits[:, j], [worst[name][d] for d in DOFS])
    for which in ("vg", "vf"):
        _, sweep = _csv(figures / f"in_flight_{which}.csv")
        low, high, count = metrics["flutter"]["speeds_m_s"]
        np.testing.assert_allclose(sweep[:, 0], np.linspace(low, high, count), rtol=1e-15)
    header, spectra = _csv(figures / "in_flight_spectra.csv")
    assert len(header) == 1 + 12
    # Each PSD integrates to its record's variance about the mean (Welch detrends each
    # segment; the Hann window's estimate scatters by a few %), which cannot exceed the mean
    # square the metrics report by more than that scatter.
    df = spectra[1, 0] - spectra[0, 0]
    assert np.all(spectra[:, 1:] >= 0.0)
    for j, d in enumerate(DOFS):
        variance = float(np.sum(spectra[:, 1 + 6 + j]) * df)  # moderate comes second
        rms = metrics["gust_response"]["rms"]["moderate"][d]
        assert variance <= 1.2 * rms**2


def test_prose_and_tables_are_the_results(chapter) -> None:
    _, result = chapter
    metrics = result.metrics
    text = " ".join(result.notes)
    flutter = metrics["flutter"]
    if flutter["flutter_speed_m_s"] is not None:
        assert f"{flutter['flutter_speed_m_s']:.2f} m/s" in text
        assert f"{flutter['flutter_frequency_hz']:.2f} Hz" in text
    spiral = next(m for m in metrics["flight_modes"] if m["mode"] == "spiral")
    if spiral["time_constant_s"] is not None and spiral["time_constant_s"] < 0:
        assert f"{math.log(2) * -spiral['time_constant_s']:.3g} s" in text
    for values in metrics["predictor"]["worst_fit_percent"].values():
        listed = ", ".join(f"{d} {values[d]:.1f} %" for d in DOFS)
        assert f"{listed} (lowest {min(values.values()):.1f} %)" in text
    modes_table = next(t for t in result.tables if t[0].startswith("Flight modes"))
    assert [row[0] for row in modes_table[2]] == [m["mode"] for m in metrics["flight_modes"]]
    fits_table = next(t for t in result.tables if t[0].startswith("Predictor fit"))
    assert len(fits_table[2]) == len(in_flight.SENSOR_SETS) * len(metrics["validation"])


def test_sensor_note_follows_the_gains(chapter) -> None:
    # The chordwise patches' note says which worst fits they raise or lower by a point or
    # more: on either side of the threshold.
    import copy

    from fusevib.report.in_flight_notes import notes

    metrics = copy.deepcopy(chapter[1].metrics)
    worst = metrics["predictor"]["worst_fit_percent"]
    worst["flap"] = dict.fromkeys(DOFS, 50.0)
    worst["flap+chordwise+tails"] = dict.fromkeys(DOFS, 50.0)
    worst["flap+chordwise"] = {**dict.fromkeys(DOFS, 50.0), "x": 51.5, "rz": 48.5, "y": 50.9}
    text = next(n for n in notes(metrics) if n.startswith("What each sensor adds"))
    assert "they raise the worst fit of x and lower that of rz by a point or more" in text
    worst["flap+chordwise"] = dict.fromkeys(DOFS, 50.0)
    text = next(n for n in notes(metrics) if n.startswith("What each sensor adds"))
    assert "they raise none by a point or more" in text
