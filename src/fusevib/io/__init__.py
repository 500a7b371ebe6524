"""Reading and writing data and models; every file is written atomically."""

from fusevib.io.atomic import atomic_write_bytes, atomic_write_text, check_writable
from fusevib.io.tables import write_columns_csv, write_signals_csv

__all__ = [
    "atomic_write_bytes",
    "atomic_write_text",
    "check_writable",
    "write_columns_csv",
    "write_signals_csv",
]
