"""Reading MATLAB ``.mat`` files (up to v7) without letting a damaged file crash the reader.

:func:`load_mat` checks the file's size against the memory budget, then walks a v5/v7 file's
element tags in the order ``scipy.io.loadmat`` reads them (:class:`_MatWalk`): a data-type
code scipy has no type for crashes the interpreter inside scipy (scipy/scipy#25349), and a
compressed variable that would unpack past the memory budget is refused before it is
inflated. What passes is read by scipy; anything scipy raises on a damaged file becomes a
:class:`~fusevib.core.exceptions.ValidationError` naming the file.
"""

from __future__ import annotations

import struct
import warnings
import zlib
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory, memory_budget
from fusevib.io.text import BINARY_MEMORY_PER_BYTE, READ_ERRORS, check_file_size, size_text


def load_mat(source: Path, *, squeeze_me: bool) -> dict[str, Any]:
    """Read a MATLAB file with ``scipy.io.loadmat``; a damaged file is a ValidationError.

    The file's size, and for compressed v7 files the size of each variable unpacked, are
    checked against the memory budget first, and v5/v7 files are walked by
    :func:`_check_mat5` before scipy reads them.

    Parameters
    ----------
    source : Path
        The file.
    squeeze_me : bool
        Passed to ``loadmat``.

    Returns
    -------
    dict
        The variables, by name.
    """
    import scipy.io
    from scipy.io.matlab import MatReadError

    check_file_size(source, bytes_per_file_byte=BINARY_MEMORY_PER_BYTE, what="MATLAB data")
    try:
        _check_mat5(source)
        with warnings.catch_warnings():  # a variable scipy cannot read is an error here
            warnings.simplefilter("error")
            content: dict[str, Any] = scipy.io.loadmat(source, squeeze_me=squeeze_me)
    except ValidationError:
        raise
    except NotImplementedError:
        raise ValidationError(
            f"{source.name} is a MATLAB v7.3 (HDF5) file; fusevib reads .mat files up to v7. "
            "Save it with save(file, '-v7')"
        ) from None
    except (MatReadError, *READ_ERRORS) as exc:  # type: ignore[misc]
        raise ValidationError(
            f"{source.name}: cannot read MATLAB file (damaged or not a .mat file): {exc}"
        ) from None
    return content


_MI_MATRIX, _MI_COMPRESSED = 14, 15
#: Data-type codes scipy's v5 reader has a type for. It looks the code of a numeric or text
#: element up in a table unchecked, and any other code crashes the interpreter (scipy 1.17,
#: scipy/scipy#25349), so such a file is refused before scipy reads it.
_MI_KNOWN = frozenset({1, 2, 3, 4, 5, 6, 7, 9, 12, 13, 16, 17, 18})
_MAX_DEPTH = 64


def _check_mat5(source: Path) -> None:
    """Follow scipy's reads through a MATLAB v5/v7 file; refuse what would crash scipy."""
    with source.open("rb") as handle:
        head = handle.read(128)
        # scipy's own test: v4 when the first bytes hold a zero, else v5/v7 from byte 124.
        if len(head) < 128 or 0 in head[:4] or head[124 + int(head[126] == ord("I"))] != 1:
            return  # not v5: scipy's pure-Python readers refuse it with an exception

        def read(pos: int, n: int) -> bytes:
            handle.seek(pos)
            return handle.read(n)

        walk = _MatWalk(read, source.stat().st_size, "<" if head[126:128] == b"IM" else ">")
        walk.source = source.name
        walk.variables(128)


def _slice(data: bytes, at: int, n: int) -> bytes:
    return data[at : at + n]


class _MatWalk:
    """The element tags of a v5 stream, read in the order scipy reads them (not by sizes)."""

    def __init__(self, read: Callable[[int, int], bytes], size: int, order: str) -> None:
        self.read, self.size, self.order = read, size, order
        self.source, self.pos, self.unpacked = "", 0, 0

    def damaged(self, what: str) -> ValidationError:
        return ValidationError(f"{self.source}: damaged MATLAB file: {what}")

    def tag(self, small: bool) -> tuple[int, int, int]:
        """Read the tag at ``pos``: type code, byte count, where the data start; skip it."""
        if self.pos + 8 > self.size:
            raise self.damaged(f"it ends inside an element at byte {self.pos}")
        word, count = struct.unpack(self.order + "II", self.read(self.pos, 8))
        if small and word >> 16:  # a small element: 2-byte count and type, 4 bytes of data
            mdtype, count, start, self.pos = word & 0xFFFF, word >> 16, self.pos + 4, self.pos + 8
        else:
            mdtype, start = word, self.pos + 8
            self.pos = start + (count + 7) // 8 * 8
        if start + count > self.size:
            raise self.damaged(f"an element of {count} bytes at byte {start - 8} passes the end")
        return mdtype, count, start

    def element(self) -> tuple[int, int, int]:
        mdtype, count, start = self.tag(small=True)
        if mdtype not in _MI_KNOWN:
            raise self.damaged(f"unknown data type {mdtype} at byte {start - 8}")
        return mdtype, count, start

    def integers(self) -> tuple[int, ...]:
        _, count, start = self.element()
        if count % 4:
            raise self.damaged(f"{count} bytes of 4-byte integers at byte {start}")
        return struct.unpack(f"{self.order}{count // 4}i", self.read(start, count // 4 * 4))

    def variables(self, pos: int) -> None:
        """Check each top-level variable, unpacking compressed ones within the memory budget."""
        while pos + 8 <= self.size:
            self.pos = pos
            mdtype, count, start = self.tag(small=False)
            pos = start + count  # scipy seeks here after each variable
            if mdtype == _MI_COMPRESSED:
                limit = int(memory_budget() / BINARY_MEMORY_PER_BYTE) + 1
                data = zlib.decompressobj().decompress(self.read(start, count), limit)
                self.unpacked += len(data)
                check_memory(
                    self.unpacked * BINARY_MEMORY_PER_BYTE,
                    f"{self.source}: {size_text(self.unpacked)} (or more) of MATLAB data",
                    advice="a smaller file",
                )
                inner = _MatWalk(partial(_slice, data), len(data), self.order)
                inner.source = self.source
                inner.matrix(0)
            elif mdtype == _MI_MATRIX:
                self.pos = start - 8
                self.matrix(0)

    def matrix(self, depth: int) -> None:
        """Check one miMATRIX element from its tag, as scipy's ``read_mi_matrix`` reads it."""
        mdtype, count, start = self.tag(small=False)
        self.pos = start
        if count == 0 or mdtype != _MI_MATRIX:
            return  # empty, or refused by scipy itself
        if depth > _MAX_DEPTH:
            raise self.damaged(f"variables nested more than {_MAX_DEPTH} deep")
        flags, dims = self.integers(), self.integers()
        self.element()  # the name
        kind = flags[0] & 0xFF
        if len(flags) != 2 or len(dims) < 2:  # scipy reads past a shorter list
            raise self.damaged(f"array flags {flags} and dimensions {dims} at byte {start}")
        if min(dims) < 0 or float(np.prod(dims, dtype=float)) > 2.0**48:
            raise self.damaged(f"impossible dimensions {dims}")
        n = int(np.prod(dims, dtype=float))
        parts = {4: 1, 5: 3, 6: 1, 7: 1, 8: 1, 9: 1, 10: 1, 11: 1, 12: 1, 13: 1, 14: 1, 15: 1}
        if kind in parts:  # text, sparse (indices and values), numbers; then imaginary parts
            for _ in range(parts[kind] + (kind != 4 and bool(flags[0] & 0x800))):
                self.element()
        elif kind in (1, 16):  # cells, function handles
            for _ in range(n if kind == 1 else 1):
                self.matrix(depth + 1)
        elif kind in (2, 3):  # structs and objects: field names, then the fields' values
            if kind == 3:
                self.element()  # the class name
            length = self.integers()
            _, names, _ = self.element()
            fields = names // length[0] if length and length[0] > 0 else 0
            for _ in range(n * fields):
                self.matrix(depth + 1)
