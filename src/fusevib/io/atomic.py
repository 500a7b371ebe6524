"""The output policy and atomic file writes: a file is either complete or absent.

**Where a command may write** (:func:`check_writable`, called before any computation):

- a new path in an existing, writable directory, or an existing *regular* file, which is
  replaced;
- never one of the command's own inputs (compared with :func:`os.path.samefile`, so hard
  links and ``./a/../data.csv`` count as the same file);
- never a directory, device, FIFO or socket;
- a symbolic link is written *through*: the link is kept and its target is replaced (the
  target must itself pass these checks).

**How** (:func:`atomic_write_bytes`): content goes to a temporary file in the target's
directory, is flushed to disk, then renamed over the target with :func:`os.replace` (atomic on
POSIX and Windows). If anything fails, the temporary file is removed and the target is left as
it was.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path

from fusevib.core.exceptions import ValidationError


def resolve_output(path: str | os.PathLike[str], name: str = "out") -> Path:
    """Return the file a write to ``path`` replaces: ``path``, or a symbolic link's target.

    Parameters
    ----------
    path : path-like
        The path the user named.
    name : str, default "out"
        The argument, for messages.

    Returns
    -------
    Path
        The path to write (symbolic links followed); a regular file or a new name.

    Raises
    ------
    ValidationError
        If the path is a directory, a device, a FIFO or a socket, or a symbolic-link loop.
    """
    given = Path(path)
    try:
        target = Path(os.path.realpath(given, strict=False))
    except OSError as exc:  # a symbolic-link loop
        raise ValidationError(f"{name}: {str(given)!r} cannot be resolved: {exc}") from None
    try:
        mode = target.stat().st_mode
    except FileNotFoundError:
        return target
    except OSError as exc:
        raise ValidationError(f"{name}: {str(given)!r} cannot be used: {exc.strerror}") from None
    if stat.S_ISDIR(mode):
        raise ValidationError(f"{name}: {str(given)!r} is a directory, expected a file path")
    if not stat.S_ISREG(mode):
        raise ValidationError(
            f"{name}: {str(given)!r} is not a regular file (a device, FIFO or socket); "
            "expected a new file name or a regular file to replace"
        )
    return target


def check_writable(
    path: str | os.PathLike[str],
    name: str = "out",
    *,
    inputs: Iterable[str | os.PathLike[str]] = (),
) -> Path:
    """Check, before any computation, that ``path`` may be written (see the module docstring).

    Parameters
    ----------
    path : path-like
        The output the user named.
    name : str, default "out"
        The argument, for messages (``"--out"``).
    inputs : iterable of path-like, optional
        The files the same command reads; the output may be none of them.

    Returns
    -------
    Path
        ``path`` as given (writes follow a symbolic link to its target).

    Raises
    ------
    ValidationError
        Naming ``name`` and the reason.
    """
    given = Path(path)
    target = resolve_output(given, name)
    parent = target.parent
    if not parent.is_dir():
        raise ValidationError(f"{name}: directory {str(given.parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValidationError(f"{name}: directory {str(given.parent)!r} is not writable")
    for source in inputs:
        if _same_file(target, Path(source)):
            raise ValidationError(
                f"{name}: {str(given)!r} is also an input ({str(source)!r}); "
                "choose another output name, the input would be overwritten"
            )
    return given


def _same_file(a: Path, b: Path) -> bool:
    """Tell whether two paths name one file (same inode, or the same resolved path)."""
    with contextlib.suppress(OSError):
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    return os.path.realpath(a) == os.path.realpath(b)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file, fsync, rename).

    Parameters
    ----------
    path : path-like
        A new file name or a regular file (replaced); a symbolic link is written through.
    data : bytes
        The whole content.

    Raises
    ------
    ValidationError
        If ``path`` is a directory, a device, a FIFO or a socket.
    """
    target = resolve_output(path, str(path))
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
    """Write ``text`` to ``path`` atomically, UTF-8 encoded, newlines as given.

    Parameters
    ----------
    path : path-like
        As for :func:`atomic_write_bytes`.
    text : str
        The whole content.
    """
    atomic_write_bytes(path, text.encode("utf-8"))
