import numpy as np
import pytest

from fusevib.core.exceptions import DimensionError, ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.io import atomic_write_text, check_writable, write_columns_csv, write_signals_csv


def test_atomic_write_leaves_old_file_on_failure(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old")

    with pytest.raises(DimensionError):
        write_columns_csv(target, ["a", "b"], np.zeros((3, 3)))
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_atomic_write_cleans_temporary_on_error(tmp_path, monkeypatch):
    import os

    target = tmp_path / "x.txt"

    def fail(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_text(target, "data")
    assert list(tmp_path.iterdir()) == []


def test_signals_csv_round_trips_exactly(tmp_path):
    t = np.arange(4) * 0.1
    values = np.column_stack([np.sin(t), np.pi * t])
    write_signals_csv(tmp_path / "s.csv", TimeSignals(time=t, values=values, names=("a", "b")))
    data = np.genfromtxt(tmp_path / "s.csv", delimiter=",", names=True)
    assert data.dtype.names == ("time", "a", "b")
    np.testing.assert_array_equal(data["b"], values[:, 1])


def test_check_writable(tmp_path):
    with pytest.raises(ValidationError, match=r"--out: directory .* does not exist"):
        check_writable(tmp_path / "missing" / "f.csv", "--out")
    with pytest.raises(ValidationError, match="is a directory"):
        check_writable(tmp_path, "--out")
    assert check_writable(tmp_path / "f.csv") == tmp_path / "f.csv"


def test_output_may_not_be_an_input(tmp_path):
    source = tmp_path / "data.csv"
    source.write_text("time,a\n0,1\n")
    link = tmp_path / "alias.csv"
    link.symlink_to(source)
    hard = tmp_path / "hard.csv"
    hard.hardlink_to(source)
    for given in (source, tmp_path / "sub" / ".." / "data.csv", link, hard):
        (tmp_path / "sub").mkdir(exist_ok=True)
        with pytest.raises(ValidationError, match=r"--out: .* is also an input \('.*data.csv'\)"):
            check_writable(given, "--out", inputs=[source])
    assert check_writable(tmp_path / "new.csv", "--out", inputs=[source]) == tmp_path / "new.csv"


def test_output_must_be_a_regular_file_or_new(tmp_path):
    import os

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(ValidationError, match=r"--out: .*pipe' is not a regular file"):
        check_writable(fifo, "--out")
    with pytest.raises(ValidationError, match="is not a regular file"):
        atomic_write_text(fifo, "data")
    assert fifo.is_fifo()
    with pytest.raises(ValidationError, match="--out: '/dev/null' is not a regular file"):
        check_writable("/dev/null", "--out")


def test_symbolic_link_is_written_through(tmp_path):
    target = tmp_path / "real.txt"
    target.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(target.name)
    atomic_write_text(check_writable(link, "--out"), "new")
    assert link.is_symlink()
    assert target.read_text() == "new"
    dangling = tmp_path / "dangling.txt"
    dangling.symlink_to("fresh.txt")
    atomic_write_text(dangling, "made")
    assert dangling.is_symlink()
    assert (tmp_path / "fresh.txt").read_text() == "made"
    loop = tmp_path / "loop"
    loop.symlink_to("loop")
    with pytest.raises(ValidationError, match=r"--out: .*loop' cannot be"):
        check_writable(loop, "--out")
