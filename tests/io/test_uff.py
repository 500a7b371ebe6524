"""Universal files through pyuff: the measured beam FRFs, and write-then-read round trips."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fusevib.analysis.frequency import FrequencyResponse, FrfQuantity
from fusevib.core.exceptions import ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.gvt.modeset import ModeSet
from fusevib.io.uff import UffFunctionType, read_uff, write_uff
from fusevib.report.gvt import GVT_DATA

DATA = GVT_DATA
BEAM = DATA / "beam_frf.uff"
#: Data set 55 writes ``%13.5e``: 6 significant digits, a rounding error of 5e-6 relative.
UFF55_RTOL = 5e-6
#: Data set 58 (ASCII, double) writes ``%20.11e``: 12 significant digits.
UFF58_RTOL = 5e-12


def _text_frfs() -> np.ndarray:
    """The beam accelerances from pyuff's ``meas_point_*.txt`` files, shape (1001, 3)."""
    return np.column_stack(
        [np.loadtxt(DATA / f"meas_point_{k}.txt", dtype=complex) for k in (1, 2, 3)]
    )


def test_beam_uff_reads_as_one_output_three_inputs_matching_the_text_files() -> None:
    data = read_uff(BEAM)
    frf = data.frf
    assert frf is not None
    assert frf.H.shape == (1001, 1, 3)
    assert frf.output_names == ("1+x",)
    assert frf.input_names == ("1+x", "2+x", "3+x")  # roving hammer, reference nodes 1-3
    np.testing.assert_array_equal(frf.frequencies_hz, np.arange(1001.0))
    text = _text_frfs()
    # Same numbers from an independent source (the text files pyuff's README wrote from).
    np.testing.assert_allclose(frf.H[:, 0, :], text, rtol=UFF58_RTOL, atol=1e-12)
    assert data.frf_quantity is FrfQuantity.ACCELERANCE  # ordinate data type 12
    assert frf.output_units == ("",)  # the file says NONE: units unknown, not assumed
    assert len(data.functions) == 3
    assert all(f.function_type is UffFunctionType.FRF for f in data.functions)
    assert data.modes is None
    assert data.time_records is None
    assert data.node_ids.shape == (0,)
    assert data.node_coordinates_m.shape == (0, 3)


def _frf(rng: np.random.Generator) -> FrequencyResponse:
    f = np.linspace(0.0, 50.0, 26)
    H = rng.normal(size=(26, 2, 3)) + 1j * rng.normal(size=(26, 2, 3))
    return FrequencyResponse(
        frequencies_hz=f,
        H=H,
        output_names=("4+z", "5-y"),
        input_names=("1+z", "2+z", "3+x"),
        output_units=("m/s^2", "m/s^2"),
        input_units=("N", "N", "N"),
    )


def test_type58_frf_round_trip(tmp_path: Path, rng: np.random.Generator) -> None:
    frf = _frf(rng)
    path = tmp_path / "frf.uff"
    write_uff(path, frf=frf)
    back = read_uff(path)
    assert back.frf is not None
    np.testing.assert_allclose(back.frf.H, frf.H, rtol=UFF58_RTOL, atol=0.0)
    np.testing.assert_allclose(back.frf.frequencies_hz, frf.frequencies_hz, rtol=1e-12)
    assert back.frf.output_names == frf.output_names
    assert back.frf.input_names == frf.input_names
    assert back.frf.output_units == frf.output_units
    assert back.frf.input_units == frf.input_units
    assert back.frf_quantity is FrfQuantity.ACCELERANCE  # from the unit m/s^2


def test_type58_time_record_round_trip(tmp_path: Path, rng: np.random.Generator) -> None:
    signals = TimeSignals(
        time=0.001 * np.arange(40),
        values=rng.normal(size=(40, 2)),
        names=("7+z", "8+x"),
        units=("m/s^2", "N"),
    )
    path = tmp_path / "time.uff"
    write_uff(path, time_records=signals)
    back = read_uff(path)
    assert back.frf is None
    assert back.time_records is not None
    np.testing.assert_allclose(back.time_records.values, signals.values, rtol=UFF58_RTOL)
    np.testing.assert_allclose(back.time_records.time, signals.time, rtol=1e-12, atol=1e-15)
    assert back.time_records.names == signals.names
    assert back.time_records.units == signals.units
    assert [f.function_type for f in back.functions] == [UffFunctionType.TIME_RESPONSE] * 2


def test_type55_real_modes_and_2411_nodes_round_trip(tmp_path: Path) -> None:
    shapes = np.array([[1.0, 0.5], [2.0, -1.0], [0.3, 0.1], [0.0, 0.7]])
    modes = ModeSet(
        natural_frequencies_hz=[12.5, 47.25],
        damping_ratios=[0.011, 0.023],
        mode_shapes=shapes,
        dof_labels=("1+z", "2+z", "3+x", "3+ry"),
    )
    coordinates = np.array([[0.0, 0.0, 0.0], [0.5, 0.125, 0.0], [1.0, -0.25, 0.0625]])
    path = tmp_path / "modes.uff"
    write_uff(path, modes=modes, node_ids=[1, 2, 3], node_coordinates_m=coordinates)
    back = read_uff(path)
    assert back.modes is not None
    assert back.modes.dof_labels == ("1+z", "2+z", "3+x", "3+ry")
    np.testing.assert_allclose(back.modes.mode_shapes, shapes, rtol=UFF55_RTOL)
    np.testing.assert_allclose(back.modes.natural_frequencies_hz, [12.5, 47.25], rtol=UFF55_RTOL)
    np.testing.assert_allclose(back.modes.damping_ratios, [0.011, 0.023], rtol=UFF55_RTOL)
    np.testing.assert_array_equal(back.node_ids, [1, 2, 3])
    # data set 2411 writes coordinates with %25.16e: exact for doubles to 1 ulp
    np.testing.assert_allclose(back.node_coordinates_m, coordinates, rtol=1e-15)


def test_type55_complex_modes_round_trip(tmp_path: Path) -> None:
    shapes = np.array([[1.0 + 0.0j, 0.5j], [2.0 - 0.25j, -1.0], [0.3, 0.1 + 0.1j]])
    modes = ModeSet([10.0, 20.0], [0.01, 0.05], shapes, ("1+z", "2+z", "3+x"))
    path = tmp_path / "complex.uff"
    write_uff(path, modes=modes)
    back = read_uff(path)
    assert back.modes is not None
    np.testing.assert_allclose(back.modes.mode_shapes, shapes, rtol=UFF55_RTOL)
    # eigenvalue -zeta w + i w sqrt(1 - zeta^2) written with 6 digits: |lambda| and
    # Re/|lambda| each carry the rounding of both parts, hence twice the tolerance
    np.testing.assert_allclose(back.modes.natural_frequencies_hz, [10.0, 20.0], rtol=2 * UFF55_RTOL)
    np.testing.assert_allclose(back.modes.damping_ratios, [0.01, 0.05], rtol=1e-4)


def test_negative_direction_is_written_as_the_opposite_sign(tmp_path: Path) -> None:
    modes = ModeSet([5.0], [0.02], np.array([[0.25], [1.0]]), ("1-z", "2+z"))
    path = tmp_path / "neg.uff"
    write_uff(path, modes=modes)
    back = read_uff(path)
    assert back.modes is not None
    assert back.modes.dof_labels == ("1+z", "2+z")
    np.testing.assert_allclose(back.modes.mode_shapes[:, 0], [-0.25, 1.0], rtol=UFF55_RTOL)


def test_write_refuses_existing_file_and_non_dof_names(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    path = tmp_path / "x.uff"
    path.write_text("keep")
    with pytest.raises(ValidationError, match="exists; pass overwrite=True"):
        write_uff(path, frf=_frf(rng))
    assert path.read_text() == "keep"
    frf = _frf(rng)
    bad = FrequencyResponse(frf.frequencies_hz, frf.H, ("acc", "5-y"), frf.input_names)
    with pytest.raises(ValidationError, match="'acc' is not a DOF label"):
        write_uff(tmp_path / "y.uff", frf=bad)
    assert not (tmp_path / "y.uff").exists()
    with pytest.raises(ValidationError, match="nothing to write"):
        write_uff(tmp_path / "z.uff")


def test_damaged_or_wrong_files_give_one_error_naming_the_file(tmp_path: Path) -> None:
    junk = tmp_path / "junk.uff"
    junk.write_bytes(b"\x00\x01 not a universal file \xff" * 10)
    with pytest.raises(ValidationError, match=r"junk\.uff"):
        read_uff(junk)
    with pytest.raises(ValidationError, match="does not exist"):
        read_uff(tmp_path / "missing.uff")
    truncated = tmp_path / "cut.uff"
    truncated.write_bytes(BEAM.read_bytes()[:3000])
    with pytest.raises(ValidationError, match=r"cut\.uff"):
        read_uff(truncated)


def test_mismatched_frequency_axes_are_refused(tmp_path: Path, rng: np.random.Generator) -> None:
    a, b = _frf(rng), _frf(rng)
    one = FrequencyResponse(a.frequencies_hz, a.H[:, :1, :1], ("1+z",), ("9+z",))
    two = FrequencyResponse(2.0 * np.asarray(b.frequencies_hz), b.H[:, :1, :1], ("2+z",), ("9+z",))
    write_uff(tmp_path / "a.uff", frf=one)
    write_uff(tmp_path / "b.uff", frf=two)
    joined = tmp_path / "joined.uff"
    joined.write_bytes((tmp_path / "a.uff").read_bytes() + (tmp_path / "b.uff").read_bytes())
    with pytest.raises(ValidationError, match=r"joined\.uff: mismatched frequency axes"):
        read_uff(joined)


def test_axis_six_digits_cannot_hold_is_written_as_binary_doubles(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    f = np.fft.rfftfreq(127, 0.01)  # step 0.7874015748... Hz
    H = rng.normal(size=(f.size, 1, 1)) + 1j * rng.normal(size=(f.size, 1, 1))
    path = tmp_path / "binary.uff"
    write_uff(path, frf=FrequencyResponse(f, H, ("1+z",), ("2+z",)))
    back = read_uff(path).frf
    assert back is not None
    np.testing.assert_array_equal(back.frequencies_hz, f)  # doubles: exact
    np.testing.assert_array_equal(back.H, H)


def test_type15_nodes_written_by_pyuff_are_read(tmp_path: Path) -> None:
    import pyuff

    path = tmp_path / "nodes15.unv"
    dset = pyuff.prepare_15(
        node_nums=[4, 9],
        def_cs=[0, 0],
        disp_cs=[0, 0],
        color=[1, 1],
        x=[0.0, 0.25],
        y=[0.5, 0.0],
        z=[0.0, -0.125],
    )
    pyuff.UFF(str(path)).write_sets([dset], mode="overwrite")
    back = read_uff(path)
    np.testing.assert_array_equal(back.node_ids, [4, 9])
    # data set 15 stores coordinates as %13.5e: these values are exact in 6 digits
    np.testing.assert_array_equal(back.node_coordinates_m, [[0.0, 0.5, 0.0], [0.25, 0.0, -0.125]])
    assert back.frf is None
    assert back.modes is None


def test_an_frf_with_nan_is_refused_before_writing(tmp_path: Path) -> None:
    H = np.ones((4, 1, 1), dtype=complex)
    H[0] = np.nan  # as estimate_frf gives where the excitation has no energy
    frf = FrequencyResponse(np.arange(4.0), H, ("1+z",), ("2+z",))
    with pytest.raises(ValidationError, match=r"frf: the FRF is NaN or infinite at 1 .* 0 Hz"):
        write_uff(tmp_path / "nan.uff", frf=frf)
    assert not (tmp_path / "nan.uff").exists()


def test_a_file_of_other_data_sets_names_them(tmp_path: Path) -> None:
    import pyuff

    units = tmp_path / "units.uff"
    dset = pyuff.prepare_164(
        units_code=1,
        units_description="SI units",
        temp_mode=1,
        length=1.0,
        force=1.0,
        temp=1.0,
        temp_offset=273.15,
    )
    pyuff.UFF(str(units)).write_sets([dset], mode="overwrite")
    with pytest.raises(
        ValidationError, match=r"units\.uff: holds universal-file data sets \[164\]"
    ):
        read_uff(units)
