"""The report's performance section shows the recorded benchmark tables, labelled as such."""

from __future__ import annotations

from fusevib.report.benchmarks import recorded, section


def test_recorded_benchmarks_are_shipped_and_rendered() -> None:
    data = recorded()
    assert {"identification", "simulation", "simulation_scaling", "predictor"} <= set(data)
    for entry in data.values():
        assert entry["command"].startswith("python benchmarks/")
        assert all(len(row) == len(entry["header"]) for row in entry["rows"])
    heading, body = section()
    assert heading == "Performance"
    assert body.count("<table>") == len(data)
    assert "Recorded " in body
    assert "SIPPY" in body
