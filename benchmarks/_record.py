"""Record a benchmark's table into the report's data file (``--record``).

``fusevib reproduce`` does not re-run the benchmarks (they need the peer libraries and minutes
of quiet machine); it shows the last recorded run of each, with its date, machine and command,
from ``src/fusevib/report/data/benchmarks.json``.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
from pathlib import Path

from fusevib.io.atomic import atomic_write_text

RESULTS = (
    Path(__file__).resolve().parent.parent
    / "src"
    / "fusevib"
    / "report"
    / "data"
    / "benchmarks.json"
)


def record(
    name: str,
    title: str,
    header: list[str],
    rows: list[list[str]],
    notes: str = "",
    *,
    name_of_script: str | None = None,
) -> None:
    """Store one benchmark table under ``name`` (replacing its previous run)."""
    data = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    data[name] = {
        "title": title,
        "command": f"python benchmarks/{name_of_script or name}.py --record",
        "date": datetime.date.today().isoformat(),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
        "header": header,
        "rows": rows,
        "notes": notes,
    }
    atomic_write_text(RESULTS, json.dumps(data, indent=1, sort_keys=True) + "\n")
