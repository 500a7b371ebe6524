"""Words in the README that summarise a recorded benchmark table, checked against the table.

``tests/test_docs_numbers.py`` ties each number in the prose to a recorded value; a verdict
("within the point asked", "only the exchanger meets it") depends on several of them and on
the issue's threshold, so it is checked here: a re-record that changes the verdict fails.
"""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BENCHMARKS = ROOT / "src" / "fusevib" / "report" / "data" / "benchmarks.json"
#: Issue 13: "No hand tuning ... should beat the default by more than a point".
TARGET_POINTS = 1.0


def _tuning() -> dict[str, dict[str, float]]:
    entry = json.loads(BENCHMARKS.read_text())["tuning"]
    header = entry["header"]
    oracle = header.index("gap (points)")
    halves = header.index("gap tuned on one validation half, scored on the other (points)")
    return {
        row[0]: {"oracle": float(row[oracle]), "halves": float(row[halves])}
        for row in entry["rows"]
    }


def test_the_readme_verdicts_on_hand_tuning_hold_for_the_recorded_table() -> None:
    readme = " ".join((ROOT / "README.md").read_text().split())
    gaps = _tuning()
    assert "only the exchanger meets it" in readme
    meets = {name for name, gap in gaps.items() if gap["oracle"] <= TARGET_POINTS}
    assert meets == {"exchanger"}
    assert "CD arm, within the point asked" in readme
    assert all(gap["halves"] <= TARGET_POINTS for gap in gaps.values()), gaps
