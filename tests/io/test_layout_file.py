"""LAYOUT.toml: patches with shared or per-patch values; errors name the file, line and key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.io.layout_file import read_layout

LAYOUT = """\
h31 = 0.4e9
h_s = 2e-3
h_b = 0.02

[[patch]]
x_start = 0.0
x_end = 0.1

[[patch]]
x_start = 0.1
x_end = 0.25
h31 = 0.38e9
"""


def test_shared_values_and_per_patch_overrides(tmp_path: Path) -> None:
    path = tmp_path / "layout.toml"
    path.write_text(LAYOUT)
    layout = read_layout(path)
    assert layout.n_patches == 2
    assert np.allclose(layout.x_start, [0.0, 0.1])
    assert np.allclose(layout.x_end, [0.1, 0.25])
    assert np.allclose(layout.h31, [0.4e9, 0.38e9])
    assert np.allclose(layout.h_b, [0.02, 0.02])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("x_end = 0.25\n", ""), r"^layout\.toml, line 9 \(\[\[patch\]\] 2\): missing key 'x_end'"),
        (("h_b = 0.02", "h_b = 0.02\ncolour = 1"), r"^layout\.toml, line 4: unknown key 'colour'"),
        (("x_end = 0.1\n", "x_end = 'far'\n"), r"^layout\.toml, line 5 .*x_end: expected a number"),
        (("h31 = 0.4e9", "h31 = "), r"^layout\.toml: "),
    ],
)
def test_errors_name_the_file_and_line(
    tmp_path: Path, change: tuple[str, str], message: str
) -> None:
    path = tmp_path / "layout.toml"
    path.write_text(LAYOUT.replace(*change, 1))
    with pytest.raises(ValidationError, match=message):
        read_layout(path)


def test_a_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(ValidationError, match=r"^file '.*none\.toml' does not exist$"):
        read_layout(tmp_path / "none.toml")


def test_a_layout_that_is_not_text_is_named(tmp_path) -> None:
    binary = tmp_path / "layout.toml"
    binary.write_bytes(b"h31 = \xff\xfe")
    with pytest.raises(ValidationError, match=r"^layout\.toml: not UTF-8 text \(byte 6\)"):
        read_layout(binary)
    marked = tmp_path / "bom.toml"  # as an editor on Windows writes it
    marked.write_text("\ufeff" + LAYOUT, encoding="utf-8")
    assert read_layout(marked).n_patches >= 1


# Each case below names the behaviour before the reader was hardened (issue 14).
@pytest.mark.parametrize(
    ("change", "message"),
    [
        # Before: OverflowError escaped.
        (("h_s = 2e-3", "h_s = 1" + "0" * 400), r"^layout\.toml: h_s: expected a finite number"),
        # Before: "x_start: contains NaN or infinite entries", without the patch or the line.
        (("x_end = 0.1\n", "x_end = nan\n"), r"^layout\.toml, line 5 .*x_end: expected a finite"),
        # Unchanged (a guard): a negative thickness.
        (("h_s = 2e-3", "h_s = -2e-3"), r"^layout\.toml: h_s: expected positive values"),
        # Before: ValueError (the int digit limit) escaped from tomllib.
        (("h_s = 2e-3", "h_s = 1" + "0" * 5000), r"^layout\.toml: Exceeds the limit"),
    ],
)  # fmt: skip
def test_bad_values_are_named_errors(tmp_path: Path, change: tuple[str, str], message: str) -> None:
    path = tmp_path / "layout.toml"
    path.write_text(LAYOUT.replace(*change, 1))
    with pytest.raises(ValidationError, match=message):
        read_layout(path)


def test_patch_entries_that_are_not_tables(tmp_path: Path) -> None:
    # Before: TypeError ("'int' object is not iterable") escaped.
    path = tmp_path / "layout.toml"
    path.write_text("h31 = 0.4e9\nh_s = 2e-3\nh_b = 0.02\npatch = [1, 2]\n")
    with pytest.raises(
        ValidationError, match=r"^layout\.toml, line \? \(\[\[patch\]\] 1\): expected a \[\[patch"
    ):
        read_layout(path)


def test_a_huge_layout_file_is_refused_before_reading(tmp_path: Path) -> None:
    # Before: the whole 10 GiB was read into memory.
    path = tmp_path / "layout.toml"
    with path.open("wb") as handle:
        handle.truncate(10 * 2**30)
    with pytest.raises(ValidationError, match=r"^layout\.toml: 10 GiB is far larger than a patch"):
        read_layout(path)
