"""Reading the text files users write by hand (aircraft and patch-layout TOML)."""

from __future__ import annotations

import os
from pathlib import Path

from fusevib.core.exceptions import ValidationError


def read_text(path: str | os.PathLike[str], *, kind: str, expected: str) -> str:
    """Read a UTF-8 text file (a byte-order mark, as editors write it, is dropped).

    Parameters
    ----------
    path : path-like
        The file.
    kind : str
        What the file is called when it is missing (``"aircraft file"``).
    expected : str
        What it should be, when it is not text (``"an aircraft TOML file"``).

    Returns
    -------
    str
    """
    source = Path(path)
    if not source.is_file():
        raise ValidationError(f"{kind} {str(source)!r} does not exist")
    try:
        return source.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValidationError(
            f"{source.name}: not UTF-8 text (byte {exc.start}); expected {expected}"
        ) from None
