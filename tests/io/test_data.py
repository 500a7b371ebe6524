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


def test_unsupported_files(tmp_path) -> None:  # type: ignore[no-untyped-def]
    hdf = tmp_path / "d.nc"
    hdf.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 32)
    with pytest.raises(ValidationError, match=r"NetCDF-4 .*NETCDF3_64BIT"):
        read_signals(hdf)
    (tmp_path / "d.xlsx").write_text("x")
    with pytest.raises(
        ValidationError, match=r"expected a \.csv, \.nc or \.mat file, got 'd\.xlsx'"
    ):
        read_signals(tmp_path / "d.xlsx")
    with pytest.raises(ValidationError, match=r"^file '.*missing\.csv' does not exist$"):
        read_signals(tmp_path / "missing.csv")
