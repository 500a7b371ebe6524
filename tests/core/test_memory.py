"""The memory budget: FUSEVIB_MAX_MEMORY, or half the machine's memory."""

import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory, memory_budget, physical_memory_bytes


@pytest.mark.parametrize(
    ("text", "expected"),
    [("1000", 1000), ("2K", 2048), ("1.5M", 1.5 * 2**20), ("8G", 8 * 2**30), ("1GiB", 2**30)],
)
def test_the_budget_reads_sizes(monkeypatch, text: str, expected: float) -> None:
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", text)
    assert memory_budget() == int(expected)


def test_the_default_budget_is_half_the_memory(monkeypatch) -> None:
    monkeypatch.delenv("FUSEVIB_MAX_MEMORY", raising=False)
    assert memory_budget() == int(0.5 * physical_memory_bytes())


def test_a_bad_budget_and_a_step_over_it_are_named(monkeypatch) -> None:
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "lots")
    with pytest.raises(ValidationError, match="FUSEVIB_MAX_MEMORY: expected a size in bytes"):
        memory_budget()
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "1G")
    check_memory(2**30, "exactly the budget")
    with pytest.raises(
        ValidationError,
        match=r"big step need about 1\.00 GiB, more than the 1\.00 GiB allowed by "
        r"FUSEVIB_MAX_MEMORY=1G; choose a smaller problem",
    ):
        check_memory(2**30 + 1, "big step")
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "100M")
    with pytest.raises(ValidationError, match=r"about 200\.0 MiB, more than the 100\.0 MiB"):
        check_memory(200 * 2**20, "a step")
    monkeypatch.delenv("FUSEVIB_MAX_MEMORY")
    with pytest.raises(ValidationError, match=r"allowed \(50% of this machine's memory; FUSEVIB"):
        check_memory(physical_memory_bytes(), "all of it")
