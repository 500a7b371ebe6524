"""FRF files: read_frf on universal files and NetCDF-3/NetCDF-4, and the NetCDF writer."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.core.exceptions import ValidationError
from fusevib.gvt.modeset import ModeSet
from fusevib.io.frf_file import read_frf, write_frf_netcdf
from fusevib.io.uff import write_uff
from fusevib.report.gvt import GVT_DATA

DATA = GVT_DATA


def _frf(rng: np.random.Generator) -> FrequencyResponse:
    H = rng.normal(size=(11, 2, 3)) + 1j * rng.normal(size=(11, 2, 3))
    return FrequencyResponse(
        frequencies_hz=np.linspace(1.0, 11.0, 11),
        H=H,
        output_names=("4+z", "acc_tail"),
        input_names=("1+z", "2+z", "shaker"),
        output_units=("m/s^2", "m/s^2"),
        input_units=("N", "N", "N"),
    )


def test_read_frf_reads_the_beam_uff() -> None:
    frf = read_frf(DATA / "beam_frf.uff")
    assert frf.H.shape == (1001, 1, 3)
    text = np.loadtxt(DATA / "meas_point_2.txt", dtype=complex)
    np.testing.assert_allclose(frf.pair("1+x", "2+x"), text, rtol=5e-12, atol=1e-12)


def test_netcdf4_round_trip_keeps_names_units_and_values(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    frf = _frf(rng)
    path = tmp_path / "frf.nc"
    gamma = rng.uniform(size=(11, 2))
    write_frf_netcdf(path, frf, coherence=gamma, attributes={"estimator": "h1", "n_averages": 5})
    assert path.read_bytes()[:4] == b"\x89HDF"  # NetCDF-4 (HDF5)
    back = read_frf(path)
    np.testing.assert_array_equal(back.H, frf.H)  # binary doubles: exact
    np.testing.assert_array_equal(back.frequencies_hz, frf.frequencies_hz)
    assert back.output_names == frf.output_names
    assert back.input_names == frf.input_names
    assert back.output_units == frf.output_units
    assert back.input_units == frf.input_units
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        np.testing.assert_array_equal(ds["coherence"].values, gamma)
        assert ds.attrs["estimator"] == "h1"
        assert int(ds.attrs["n_averages"]) == 5
        assert ds["frequency"].attrs["units"] == "Hz"


def test_netcdf3_file_in_the_same_layout_is_read(tmp_path: Path, rng: np.random.Generator) -> None:
    frf = _frf(rng)
    H = np.asarray(frf.H)
    ds = xr.Dataset(
        {
            "H_real": (("frequency", "output", "input"), H.real),
            "H_imag": (("frequency", "output", "input"), H.imag),
        },
        coords={
            "frequency": np.asarray(frf.frequencies_hz),
            "output": list(frf.output_names),
            "input": list(frf.input_names),
        },
    )
    path = tmp_path / "frf3.nc"
    ds.to_netcdf(path, engine="scipy")  # NetCDF-3 (64-bit offset), written by xarray directly
    assert path.read_bytes()[:3] == b"CDF"
    back = read_frf(path)
    np.testing.assert_array_equal(back.H, H)
    assert back.output_names == frf.output_names
    assert back.output_units == ("", "")


def test_bad_frf_files_name_the_file(tmp_path: Path, rng: np.random.Generator) -> None:
    modes_only = tmp_path / "modes.uff"
    write_uff(modes_only, modes=ModeSet([3.0], [0.01], np.ones((1, 1)), ("1+z",)))
    with pytest.raises(ValidationError, match=r"modes\.uff: no FRF records \(data set 58"):
        read_frf(modes_only)
    nodes_only = tmp_path / "nodes.unv"
    write_uff(nodes_only, node_ids=[1, 2], node_coordinates_m=np.zeros((2, 3)))
    with pytest.raises(ValidationError, match=r"nodes\.unv: no FRF records"):
        read_frf(nodes_only)
    signals = tmp_path / "signals.nc"
    xr.Dataset({"acc": ("time", np.zeros(4))}, coords={"time": np.arange(4.0)}).to_netcdf(
        signals, engine="h5netcdf"
    )
    with pytest.raises(ValidationError, match=r"signals\.nc: no variable 'H_real'"):
        read_frf(signals)
    junk = tmp_path / "junk.nc"
    junk.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\x00" * 64)
    with pytest.raises(ValidationError, match=r"junk\.nc: cannot read NetCDF"):
        read_frf(junk)
    (tmp_path / "frf.csv").write_text("f,H\n")
    with pytest.raises(ValidationError, match="expected an FRF file"):
        read_frf(tmp_path / "frf.csv")
    with pytest.raises(ValidationError, match="does not exist"):
        read_frf(tmp_path / "missing.nc")


def test_netcdf_writer_refuses_existing_file(tmp_path: Path, rng: np.random.Generator) -> None:
    path = tmp_path / "frf.nc"
    path.write_text("keep")
    with pytest.raises(ValidationError, match="exists; pass overwrite=True"):
        write_frf_netcdf(path, _frf(rng))
    assert path.read_text() == "keep"
    write_frf_netcdf(path, _frf(rng), overwrite=True)
    assert read_frf(path).H.shape == (11, 2, 3)


def test_damaged_netcdf4_files_are_one_validation_error(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    """Overwritten bytes anywhere give a ValidationError naming the file.

    Nothing may be printed by a finalizer either: pytest turns an "Exception ignored" into a
    failure (h5netcdf 1.9 printed one for files h5py opens but cannot read the root of).
    """
    path = tmp_path / "frf.nc"
    write_frf_netcdf(path, _frf(rng))
    good = path.read_bytes()
    damaged = tmp_path / "damaged.nc"
    messages = []
    for _ in range(60):
        data = bytearray(good)
        start = int(rng.integers(0, len(data)))
        data[start : start + int(rng.integers(1, 200))] = b"\x00\xff" * 7
        damaged.write_bytes(bytes(data))
        try:
            read_frf(damaged)  # bytes that no reader looks at may leave it readable
        except ValidationError as exc:
            messages.append(str(exc))
    assert len(messages) > 10
    assert all("damaged.nc" in message for message in messages)
