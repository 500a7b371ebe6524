"""CSV tables: a header row, then one row per sample, full float precision."""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Sequence

import numpy as np

from fusevib.core.exceptions import DimensionError
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import FloatArray
from fusevib.io.atomic import atomic_write_text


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
