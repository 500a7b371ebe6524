"""The report's performance section: the last recorded run of each benchmark.

``fusevib reproduce`` does not re-run ``benchmarks/`` (they need the peer libraries, SIPPY and
nfoursid, and minutes of a quiet machine). Each benchmark, run with ``--record``, stores its
table with its date, machine and command in ``data/benchmarks.json``, shipped with the package;
this section shows those tables as recorded, labelled as such.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

from fusevib.report import html

ORDER = ("identification", "simulation", "simulation_scaling", "predictor")


def recorded() -> dict[str, Any]:
    """Read the recorded benchmark tables (empty when none is shipped)."""
    source = resources.files("fusevib.report").joinpath("data/benchmarks.json")
    if not source.is_file():
        return {}
    data: dict[str, Any] = json.loads(source.read_text(encoding="utf-8"))
    return data


def section() -> tuple[str, str]:
    """``(heading, inner_html)`` of the performance section."""
    data = recorded()
    intro = (
        "fusevib against the tools a user would otherwise pick, from the benchmark scripts in "
        "benchmarks/. These are recorded runs, not re-run by this command: each table says "
        "when, where and how it was made."
    )
    body = f"<p>{html.escape(intro)}</p>"
    if not data:
        return "Performance", body + "<p>No benchmark run is recorded in this installation.</p>"
    for name in [*ORDER, *sorted(set(data) - set(ORDER))]:
        if name not in data:
            continue
        entry = data[name]
        caption = (
            f"{entry['title']}. Recorded {entry['date']} on {entry['machine']}: {entry['command']}."
        )
        body += html.simple_table(caption, entry["header"], entry["rows"])
        if entry.get("notes"):
            body += f"<p>{html.escape(entry['notes'])}</p>"
    return "Performance", body
