"""Atomic file writes: a file is either complete or absent, never half-written.

Content goes to a temporary file in the target's directory, is flushed to disk, then
renamed over the target with :func:`os.replace` (atomic on POSIX and Windows). If anything
fails, the temporary file is removed and the target is left as it was.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from fusevib.core.exceptions import ValidationError


def check_writable(path: str | os.PathLike[str], name: str = "out") -> Path:
    """Check that ``path`` can be written (its directory exists, it is not a directory).

    Raises
    ------
    ValidationError
        Naming ``name`` and the reason, before any computation is spent.
    """
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    if target.is_dir():
        raise ValidationError(f"{name}: {str(target)!r} is a directory, expected a file path")
    if not parent.is_dir():
        raise ValidationError(f"{name}: directory {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK):
        raise ValidationError(f"{name}: directory {str(parent)!r} is not writable")
    return target


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file, fsync, rename)."""
    target = Path(path)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp_name, 0o644)
        os.replace(tmp_name, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically, UTF-8 encoded, newlines as given."""
    atomic_write_bytes(path, text.encode("utf-8"))
