"""Reading files safely: a size check before any read, and UTF-8 text with a clear error.

Every reader calls :func:`check_file_size` before it reads a byte, so that a file far larger
than memory (a 10 GB log, a sparse file) is refused at once with the numbers instead of
filling memory first. The hand-written TOML files (aircraft, patch layout) also have a plain
size cap, :data:`MAX_TOML_BYTES`.
"""

from __future__ import annotations

import os
import struct
import zlib
from pathlib import Path

from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory

#: Largest hand-written TOML file read. An aircraft description is about 3 KiB and a patch
#: layout about 100 bytes per patch, so 16 MiB leaves room for 100 000 generated patches while
#: refusing, before any read, a file that cannot be a description (a log renamed ``.toml``).
MAX_TOML_BYTES = 16 * 2**20
#: Bytes of memory per byte of TOML text: tomllib makes a Python object of each value (a
#: float is 24 bytes, its list slot 8, from as little as 2 bytes of text such as ``1,``).
TOML_MEMORY_PER_BYTE = 32.0


#: Peak bytes per byte of (uncompressed) NetCDF or MATLAB data: the arrays read (1), their
#: float64 copies (1 for doubles, more for narrower types), the columns stacked and split (2).
BINARY_MEMORY_PER_BYTE = 8.0
#: What scipy's readers raise on a damaged file (random bytes, truncation, a bad header).
READ_ERRORS: tuple[type[BaseException], ...] = (OSError, EOFError, ValueError, TypeError)
READ_ERRORS += (IndexError, KeyError, AttributeError, OverflowError, MemoryError, Warning)
READ_ERRORS += (NotImplementedError, UnboundLocalError, ZeroDivisionError, struct.error)
READ_ERRORS += (zlib.error,)


def size_text(n_bytes: float) -> str:
    """Return ``n_bytes`` for a message: ``"10.0 GiB"``, ``"16 MiB"``, ``"512 bytes"``."""
    for power, unit in ((3, "GiB"), (2, "MiB"), (1, "KiB")):
        if n_bytes >= 1024**power:
            value = n_bytes / 1024**power
            return f"{value:.0f} {unit}" if value == int(value) else f"{value:.1f} {unit}"
    return f"{n_bytes:.0f} bytes"


def check_file_size(
    source: Path,
    *,
    bytes_per_file_byte: float,
    what: str,
    max_bytes: int | None = None,
    description: str = "",
) -> int:
    """Refuse a file too large to read, before reading it.

    Parameters
    ----------
    source : Path
        The file (it exists).
    bytes_per_file_byte : float
        Peak memory the reader needs per byte of the file (a generous estimate, justified
        where each reader defines it).
    what : str
        The format, for the messages (``"CSV"``, ``"TOML"``).
    max_bytes : int, optional
        A plain cap on the file's size, for files that are written by hand.
    description : str
        What the file describes, when ``max_bytes`` is given (``"an aircraft description"``).

    Returns
    -------
    int
        The file's size (bytes).
    """
    size = source.stat().st_size
    if max_bytes is not None and size > max_bytes:
        raise ValidationError(
            f"{source.name}: {size_text(size)} is far larger than {description}; expected a "
            f"{what} file of at most {size_text(max_bytes)}"
        )
    check_memory(
        size * bytes_per_file_byte,
        f"{source.name}: {size_text(size)} of {what} and the values read from it",
        advice="a smaller file",
    )
    return size


def read_text(
    path: str | os.PathLike[str],
    *,
    kind: str,
    expected: str,
    bytes_per_file_byte: float = TOML_MEMORY_PER_BYTE,
    what: str = "TOML",
    description: str | None = None,
) -> str:
    """Read a UTF-8 text file (a byte-order mark, as editors write it, is dropped).

    The file's size is checked first (:func:`check_file_size`); line ends are read as
    newlines whatever the file uses (LF, CRLF or CR).

    Parameters
    ----------
    path : path-like
        The file.
    kind : str
        What the file is called when it is missing (``"aircraft file"``).
    expected : str
        What it should be, when it is not text (``"an aircraft TOML file"``).
    bytes_per_file_byte : float
        Peak memory of the reader per byte of the file.
    what : str
        The format, for a size message (``"TOML"``, ``"CSV"``).
    description : str, optional
        What a hand-written file describes (``"an aircraft description"``); when given, the
        file may be at most :data:`MAX_TOML_BYTES`.

    Returns
    -------
    str
    """
    source = Path(path)
    if not source.is_file():
        raise ValidationError(f"{kind} {str(source)!r} does not exist")
    check_file_size(
        source,
        bytes_per_file_byte=bytes_per_file_byte,
        what=what,
        max_bytes=None if description is None else MAX_TOML_BYTES,
        description=description or "",
    )
    try:
        return source.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        with source.open("rb") as handle:  # the decoder counts from after a byte-order mark
            start = exc.start + (3 if handle.read(3) == b"\xef\xbb\xbf" else 0)
        raise ValidationError(
            f"{source.name}: not UTF-8 text (byte {start}); expected {expected}"
        ) from None
