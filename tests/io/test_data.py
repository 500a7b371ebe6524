import io

import numpy as np
import pytest
import scipy.io

from fusevib.core.exceptions import ValidationError
from fusevib.io.data import read_signals
from fusevib.io.tables import write_columns_csv


def _table(rng: np.random.Generator, n: int = 50) -> tuple[np.ndarray, np.ndarray]:
    return np.arange(n) * 0.002 + 1.0, rng.standard_normal((n, 2))


def test_csv_round_trip_and_uniform_time(tmp_path, rng: np.random.Generator) -> None:  # type: ignore[no-untyped-def]
    t, v = _table(rng)
    path = tmp_path / "d.csv"
    write_columns_csv(path, ["time", "F", "z"], np.column_stack([t, v]))
    signals = read_signals(path)
    assert signals.names == ("F", "z")
    assert np.array_equal(signals.values, v)
    assert signals.dt == pytest.approx(0.002, rel=1e-12)


def test_csv_with_time_printed_to_few_digits_is_uniform(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "d.csv"
    rows = "\n".join(f"{k / 3:.4f},{k}" for k in range(30))  # dt = 0.3333 s, rounded to 1e-4
    path.write_text("time,a\n" + rows + "\n")
    assert read_signals(path).dt == pytest.approx(29 / 3 / 29, rel=1e-5)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "time,a\n0,1\n0.1,nan\n0.2,3\n",
            r"line 3, column 'a' has a NaN or infinite value \(nan\); expected a finite",
        ),
        (
            "time,a\n0,1\n0.1,2\n0.1,3\n",
            r"line 4: time must increase, but 0\.1 s follows 0\.1 s \(line 3\)",
        ),
        (
            "time,a\n0,1\n0.1,2\n0.2,3\n0.4,4\n",
            r"time steps are not uniform: the step from line 4 to line 5 is 0\.2 s",
        ),
        ("a,b\n0,1\n1,2\n", "expected a 'time' column"),
        ("0,1\n1,2\n", "expected a header row of names"),
        ("time,a\n0,1,2\n", r"^bad\.csv: line 2 has 3 fields, the header has 2$"),
        ("time,a\n0,x\n", r"^bad\.csv: line 2, column 'a': 'x' is not a number$"),
        ("time,a,a\n0,1,2\n1,2,3\n", "repeated column names: a"),
        ("time,a\n", "no data rows"),
    ],
)
def test_bad_csv_is_refused_with_a_reason(tmp_path, text: str, message: str) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValidationError, match=message) as caught:
        read_signals(path)
    assert str(caught.value).startswith("bad.csv: ")  # the file, not a command-line name


def test_netcdf3_and_mat(tmp_path, rng: np.random.Generator) -> None:  # type: ignore[no-untyped-def]
    t, v = _table(rng)
    nc_path = tmp_path / "d.nc"
    with scipy.io.netcdf_file(nc_path, "w") as nc:
        nc.createDimension("time", t.size)
        time = nc.createVariable("time", "d", ("time",))
        time[:] = t
        force = nc.createVariable("F", "d", ("time",))
        force[:] = v[:, 0]
        force.units = "N"
        z = nc.createVariable("z", "d", ("time",))
        z[:] = v[:, 1]
    signals = read_signals(nc_path)
    assert signals.names == ("F", "z")
    assert signals.units == ("N", "")
    assert np.array_equal(signals.values, v)
    mat_path = tmp_path / "d.mat"
    scipy.io.savemat(mat_path, {"time": t, "F": v[:, 0], "z": v[:, 1]})
    signals = read_signals(mat_path)
    assert set(signals.names) == {"F", "z"}
    assert np.array_equal(signals.channel("z"), v[:, 1])


def test_netcdf4_is_read_like_netcdf3(tmp_path, rng: np.random.Generator) -> None:  # type: ignore[no-untyped-def]
    import xarray as xr

    t, v = _table(rng)
    path = tmp_path / "d4.nc"
    ds = xr.Dataset(
        {"F": ("time", v[:, 0], {"units": "N"}), "z": ("time", v[:, 1]), "gain": 2.5},
        coords={"time": ("time", t, {"units": "s"})},
    )
    ds.to_netcdf(path, engine="h5netcdf")
    assert path.read_bytes()[:4] == b"\x89HDF"
    signals = read_signals(path)
    assert signals.names == ("F", "z")  # the scalar 'gain' is not a channel
    assert signals.units == ("N", "")
    assert np.array_equal(signals.values, v)
    assert signals.dt == pytest.approx(0.002, rel=1e-12)
    matrix = tmp_path / "m4.nc"
    xr.Dataset({"F": (("time", "leg"), v)}, coords={"time": t}).to_netcdf(matrix, engine="h5netcdf")
    with pytest.raises(ValidationError, match=r"m4\.nc: variable 'F' has dimensions \(time, leg\)"):
        read_signals(matrix)
    gap = tmp_path / "gap4.nc"
    filled = v[:, 0].copy()
    filled[7] = -999.0
    xr.Dataset({"F": ("time", filled)}, coords={"time": t}).to_netcdf(
        gap, engine="h5netcdf", encoding={"F": {"_FillValue": -999.0}}
    )
    with pytest.raises(ValidationError, match=r"gap4\.nc: sample 8, column 'F' has a NaN"):
        read_signals(gap)


def test_unsupported_files(tmp_path) -> None:  # type: ignore[no-untyped-def]
    hdf = tmp_path / "d.nc"
    hdf.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 32)  # an HDF5 signature, then nothing
    with pytest.raises(ValidationError, match=r"^d\.nc: cannot read NetCDF-4 \(HDF5\)"):
        read_signals(hdf)
    (tmp_path / "d.xlsx").write_text("x")
    with pytest.raises(
        ValidationError, match=r"expected a \.csv, \.nc or \.mat file, got 'd\.xlsx'"
    ):
        read_signals(tmp_path / "d.xlsx")
    with pytest.raises(ValidationError, match=r"^file '.*missing\.csv' does not exist$"):
        read_signals(tmp_path / "missing.csv")


# Each test below names the behaviour before the readers were hardened (issue 14).


def _write(tmp_path, name: str, data: bytes | str):  # type: ignore[no-untyped-def]
    path = tmp_path / name
    if isinstance(data, str):
        path.write_text(data, encoding="utf-8")
    else:
        path.write_bytes(data)
    return path


def test_csv_with_a_byte_order_mark_is_read(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: "expected a 'time' column (s)" (the header began with "\ufefftime").
    path = _write(tmp_path, "data.csv", b"\xef\xbb\xbftime,a\r\n0,1\r\n1,2\r\n\r\n\n")
    signals = read_signals(path)
    assert signals.names == ("a",)
    assert np.array_equal(signals.values[:, 0], [1.0, 2.0])


def test_csv_that_is_not_utf8_names_the_byte(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: UnicodeDecodeError escaped (the CLI's "failed: UnicodeDecodeError", exit 1).
    path = _write(tmp_path, "data.csv", b"time,a\n0,1\n1,\xff2\n")
    with pytest.raises(
        ValidationError, match=r"^data\.csv: not UTF-8 text \(byte 13\); expected a CSV file"
    ):
        read_signals(path)
    marked = _write(tmp_path, "marked.csv", b"\xef\xbb\xbftime,a\n0,1\n1,\xff2\n")
    with pytest.raises(ValidationError, match=r"^marked\.csv: not UTF-8 text \(byte 16\)"):
        read_signals(marked)  # the offset counts the byte-order mark


def test_ragged_csv_names_the_line_and_field_counts(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: "the number of columns changed from 4 to 3 at row 4; use `usecols` ...".
    path = _write(tmp_path, "data.csv", "time,a,b,F1\n0,1,2,3\n1,1,2,3\n2,1,2,3\n3,1,2\n")
    with pytest.raises(
        ValidationError, match=r"^data\.csv: line 5 has 3 fields, the header has 4$"
    ):
        read_signals(path)


def test_long_row_then_short_row_is_not_reshaped(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: read without error as two rows [0, 1] and [2, 1] (the fast path only counted
    # numbers), shifting every later value by one column.
    path = _write(tmp_path, "data.csv", "time,a\n0,1,2\n1\n")
    with pytest.raises(
        ValidationError, match=r"^data\.csv: line 2 has 3 fields, the header has 2$"
    ):
        read_signals(path, require_uniform=False)


def test_a_word_in_the_numbers_names_line_and_column(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: "could not convert string 'abc' to float64 at row 5, column 3." (0-based data
    # row, 1-based column number).
    rows = "".join(f"{k},1,2\n" for k in range(5)) + "5,1,abc\n"
    path = _write(tmp_path, "data.csv", "time,a,F1\n" + rows)
    with pytest.raises(
        ValidationError, match=r"^data\.csv: line 7, column 'F1': 'abc' is not a number$"
    ):
        read_signals(path)


def test_line_numbers_count_blank_and_comment_lines(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: "at data row 2" although the NaN is on line 6 of the file.
    path = _write(tmp_path, "data.csv", "time,a\n# logged 2024\n0,1\n\n0.1,2\n0.2,nan\n")
    with pytest.raises(ValidationError, match=r"^data\.csv: line 6, column 'a' has a NaN"):
        read_signals(path)
    path.write_text("time,a\n# logged 2024\n0,1  # first\n\n0.1,2\n")
    assert read_signals(path).n_samples == 2


def test_a_huge_sparse_csv_is_refused_before_reading(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    # Before: the whole 10 GiB was read into memory.
    import tracemalloc

    path = tmp_path / "data.csv"
    with path.open("wb") as handle:
        handle.write(b"time,a\n")
        handle.truncate(10 * 2**30)
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "4G")
    tracemalloc.start()
    try:
        with pytest.raises(
            ValidationError, match=r"^data\.csv: 10 GiB of CSV and the values read from it need"
        ):
            read_signals(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20


def _mat_bytes(variables: dict, **options) -> bytes:  # type: ignore[no-untyped-def, type-arg]
    buffer = io.BytesIO()
    scipy.io.savemat(buffer, variables, **options)
    return buffer.getvalue()


@pytest.mark.parametrize(
    "damage",
    ["random", "truncated", "text", "empty", "flipped type code"],
)
def test_damaged_mat_is_refused_with_the_file_name(tmp_path, damage: str) -> None:  # type: ignore[no-untyped-def]
    # Before: random bytes raised IndexError or TypeError, a truncated file MatReadError, and a
    # type code scipy has no table entry for crashed the interpreter (segmentation fault).
    t = np.arange(10) * 0.1
    good = _mat_bytes({"time": t, "u": np.sin(t)})
    data = {
        "random": np.random.default_rng(1).bytes(300),
        "truncated": good[:100],
        "text": b"time,u\n0,1\n",
        "empty": b"",
        # the real part of 'time' (its tag follows the name) claims type code 8
        "flipped type code": good.replace(b"time\x09", b"time\x08", 1),
    }[damage]
    path = _write(tmp_path, "data.mat", data)
    with pytest.raises(ValidationError, match=r"^data\.mat(:| is)"):
        read_signals(path)


def test_a_compressed_mat_is_unpacked_within_the_memory_budget(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    # Before: unpacked whole whatever its size (here 16 MiB from a 16 KiB file).
    data = _mat_bytes({"u": np.zeros(2**21)}, do_compression=True)
    assert len(data) < 2**15
    path = _write(tmp_path, "data.mat", data)
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "64M")
    with pytest.raises(ValidationError, match=r"^data\.mat: .* of MATLAB data need about"):
        read_signals(path)


def test_mat_variables_of_the_wrong_shape_are_named(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: 'u' was dropped without a word; selecting it later said "unknown column 'u'".
    t = np.arange(1000) * 0.01
    path = tmp_path / "data.mat"
    scipy.io.savemat(path, {"time": t, "u": np.zeros((1000, 2))})
    with pytest.raises(
        ValidationError,
        match=r"^data\.mat: variable 'u' has shape \(1000, 2\); expected a vector of 1000 "
        r"samples \(one variable per channel\)$",
    ):
        read_signals(path)
    scipy.io.savemat(path, {"time": t, "u": np.zeros(999)})
    with pytest.raises(ValidationError, match=r"variable 'u' has shape \(1, 999\); expected a"):
        read_signals(path)
    row, column = np.sin(t)[None, :], np.cos(t)[:, None]
    scipy.io.savemat(path, {"time": t, "r": row, "c": column, "fs": 100.0, "note": "run 3"})
    signals = read_signals(path)  # row and column vectors are channels; scalars, text ignored
    assert set(signals.names) == {"r", "c"}
    assert np.array_equal(signals.channel("c"), column[:, 0])


def test_netcdf_matrix_along_time_and_damaged_netcdf(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Before: a (time, channel) variable was dropped without a word; a damaged header raised
    # IndexError.
    path = tmp_path / "d.nc"
    with scipy.io.netcdf_file(path, "w") as nc:
        nc.createDimension("time", 5)
        nc.createDimension("channel", 2)
        nc.createVariable("time", "d", ("time",))[:] = np.arange(5.0)
        nc.createVariable("u", "d", ("time", "channel"))[:] = np.zeros((5, 2))
        nc.createVariable("gain", "d", ("channel",))[:] = [1.0, 2.0]  # not along time: ignored
    with pytest.raises(
        ValidationError,
        match=r"^d\.nc: variable 'u' has dimensions \(time, channel\), shape \(5, 2\); "
        r"expected one 1-D variable per channel along 'time'$",
    ):
        read_signals(path)
    damaged = _write(tmp_path, "bad.nc", path.read_bytes()[:60])
    with pytest.raises(ValidationError, match=r"^bad\.nc: cannot read NetCDF"):
        read_signals(damaged)
