"""Which directories ``fusevib reproduce`` may write, and how it replaces an earlier report."""

import os

import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.report.directory import (
    MARKER,
    REPORT_ENTRIES,
    check_report_directory,
    install_report,
    marker_text,
)


def _staged(parent, text):
    staging = parent / ".rep.tmp-1"
    (staging / "figures").mkdir(parents=True)
    (staging / "figures" / "f.png").write_text(text)
    for name in ("report.html", "metrics.json"):
        (staging / name).write_text(text)
    (staging / MARKER).write_text(marker_text("0"))
    return staging


def test_new_and_empty_directories_are_accepted(tmp_path):
    assert check_report_directory(tmp_path / "new") == tmp_path / "new"
    (tmp_path / "empty").mkdir()
    assert check_report_directory(tmp_path / "empty") == tmp_path / "empty"


def test_foreign_non_empty_directory_needs_force(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(
        ValidationError, match=r"out: .* non-empty directory .* no \.fusevib-report"
    ):
        check_report_directory(tmp_path)
    assert check_report_directory(tmp_path, force=True) == tmp_path


def test_file_and_missing_parent_are_refused(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(ValidationError, match=r"out: .* exists and is not a directory"):
        check_report_directory(tmp_path / "f")
    with pytest.raises(ValidationError, match=r"out: directory .* does not exist"):
        check_report_directory(tmp_path / "a" / "b")


def test_install_keeps_the_users_files(tmp_path):
    target = tmp_path / "rep"
    install_report(_staged(tmp_path, "first"), target)
    assert sorted(os.listdir(target)) == sorted(REPORT_ENTRIES)
    (target / "notes.txt").write_text("mine")
    (target / "figures" / "stale.png").write_text("old figure")
    check_report_directory(target)  # an earlier report: no force needed
    install_report(_staged(tmp_path, "second"), target)
    assert (target / "notes.txt").read_text() == "mine"
    assert (target / "report.html").read_text() == "second"
    assert sorted(os.listdir(target / "figures")) == ["f.png"]
    assert sorted(os.listdir(tmp_path)) == ["rep"]  # no staging or backup left


def test_failed_install_puts_the_old_report_back(tmp_path, monkeypatch):
    target = tmp_path / "rep"
    install_report(_staged(tmp_path, "first"), target)
    staging = _staged(tmp_path, "second")
    real_replace = os.replace
    calls = []

    def failing(src, dst):
        calls.append(dst)
        if str(dst).endswith("metrics.json") and str(src).startswith(str(staging)):
            raise OSError("disk full")
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", failing)
    with pytest.raises(OSError, match="disk full"):
        install_report(staging, target)
    monkeypatch.undo()
    assert (target / "report.html").read_text() == "first"
    assert (target / "metrics.json").read_text() == "first"
    assert (target / "figures" / "f.png").read_text() == "first"
