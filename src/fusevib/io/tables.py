"""CSV tables: a header row, then one row per sample, full float precision."""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Sequence

import numpy as np

from fusevib.core.exceptions import DimensionError
from fusevib.core.memory import check_memory
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray
from fusevib.io.atomic import atomic_write_text

#: Peak bytes of memory per number while a CSV text is built: the ``repr`` string (about 70
#: bytes as a Python object), its slot in the row list, and its share of the final text.
CSV_BYTES_PER_VALUE = 120


def check_csv_memory(n_rows: int, n_columns: int, what: str, *, advice: str) -> None:
    """Refuse a CSV table whose text would not fit the memory budget, before it is built.

    Parameters
    ----------
    n_rows, n_columns : int
        Size of the table.
    what : str
        The argument that sized it, for the message (``"--dt"``).
    advice : str
        What to choose instead.
    """
    check_memory(
        float(n_rows) * n_columns * CSV_BYTES_PER_VALUE,
        f"{what}: {n_rows} rows of {n_columns} columns as CSV text",
        advice=advice,
    )


def columns_csv_text(header: Sequence[str], columns: FloatArray) -> str:
    """CSV text for ``columns`` (shape (n_rows, n_columns)) under ``header``.

    Numbers are written with ``repr`` precision (17 significant digits), so reading the file
    back gives the same floats.
    """
    data = np.asarray(columns, dtype=float)
    if data.ndim != 2 or data.shape[1] != len(header):
        raise DimensionError(
            f"columns: expected shape (n_rows, {len(header)}) to match the header, got {data.shape}"
        )
    check_csv_memory(data.shape[0], data.shape[1], "columns", advice="fewer rows")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([[repr(float(v)) for v in row] for row in data])
    return buffer.getvalue()


def write_columns_csv(
    path: str | os.PathLike[str], header: Sequence[str], columns: FloatArray
) -> None:
    """Write a CSV file atomically: ``header`` then the rows of ``columns``."""
    atomic_write_text(path, columns_csv_text(header, columns))


def write_signals_csv(path: str | os.PathLike[str], signals: TimeSignals) -> None:
    """Write ``signals`` as CSV: a ``time`` column (s), then one column per channel."""
    data = np.column_stack([signals.time, signals.values])
    write_columns_csv(path, ("time", *signals.names), data)
