"""The report directory: which directory ``fusevib reproduce`` may write, and how it writes it.

A report is built in a hidden staging directory next to ``DIR`` and moved into place only when
every stage has succeeded. ``DIR`` may be

- a new path, or an empty directory: the staging directory becomes ``DIR``;
- a directory that holds the :data:`MARKER` file, so an earlier report: the report's own
  entries (:data:`REPORT_ENTRIES`) are replaced one by one, and anything else a user put there
  is kept;
- any other non-empty directory only with ``force=True`` (``--force``), in the same way.

If moving an entry fails, the entries already moved are put back, so ``DIR`` holds either the
complete new report or the old one.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
from pathlib import Path

from fusevib.core.exceptions import ValidationError

#: The file that marks a directory as written by ``fusevib reproduce``.
MARKER = ".fusevib-report"
#: What a report consists of; nothing else in the directory is ever touched.
REPORT_ENTRIES = ("report.html", "metrics.json", "figures", MARKER)


def check_report_directory(out: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Check, before any stage runs, that ``out`` may receive a report.

    Parameters
    ----------
    out : path-like
        The report directory.
    force : bool, default False
        Also write into a non-empty directory without the marker (replacing only
        :data:`REPORT_ENTRIES` there).

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    ValidationError
        Naming ``out`` and the reason.
    """
    target = Path(out)
    parent = Path(os.path.realpath(target)).parent
    if target.exists() and not target.is_dir():
        raise ValidationError(f"out: {str(target)!r} exists and is not a directory")
    if not parent.is_dir():
        raise ValidationError(f"out: directory {str(target.parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValidationError(f"out: directory {str(target.parent)!r} is not writable")
    if target.is_dir():
        if not os.access(target, os.W_OK | os.X_OK):
            raise ValidationError(f"out: directory {str(target)!r} is not writable")
        entries = list(target.iterdir())
        if entries and not (target / MARKER).is_file() and not force:
            raise ValidationError(
                f"out: {str(target)!r} is a non-empty directory that 'fusevib reproduce' did "
                f"not write (it has no {MARKER} file); choose a new or empty directory, or "
                f"use `force` to replace only {', '.join(REPORT_ENTRIES[:3])} in it"
            )
    return target


def marker_text(version: str) -> str:
    """Return the marker file's content (JSON naming the program and its version).

    Parameters
    ----------
    version : str
        The fusevib version that wrote the report.

    Returns
    -------
    str
    """
    record = {"written_by": "fusevib reproduce", "fusevib_version": version}
    return json.dumps(record) + "\n"


def install_report(staging: Path, target: Path) -> None:
    """Move a complete staged report into ``target`` (see the module docstring).

    Parameters
    ----------
    staging : Path
        The staging directory, holding :data:`REPORT_ENTRIES`; removed afterwards.
    target : Path
        The report directory, checked by :func:`check_report_directory`.
    """
    if not target.exists():
        os.replace(staging, target)
        return
    backup = staging.with_name(f".old{staging.name}")
    backup.mkdir()
    moved: list[str] = []
    try:
        for name in REPORT_ENTRIES:
            new, old = staging / name, target / name
            if not new.exists() and not new.is_symlink():
                continue
            if old.exists() or old.is_symlink():
                os.replace(old, backup / name)
            moved.append(name)
            os.replace(new, old)
    except BaseException:
        for name in reversed(moved):
            with contextlib.suppress(OSError):
                if (target / name).exists():
                    os.replace(target / name, staging / name)
                if (backup / name).exists() or (backup / name).is_symlink():
                    os.replace(backup / name, target / name)
        shutil.rmtree(backup, ignore_errors=True)
        raise
    shutil.rmtree(backup, ignore_errors=True)
    shutil.rmtree(staging, ignore_errors=True)
