"""What a report chapter contributes: metrics, thesis-comparison rows, figures, tables, notes."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fusevib.core.exceptions import ValidationError
from fusevib.report import plots
from fusevib.structure.aircraft import AircraftConfig

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass
class ChapterResult:
    """What a chapter contributes to the report."""

    metrics: dict[str, Any]
    comparison: list[dict[str, Any]]
    figures: list[tuple[str, str, bytes]] = field(default_factory=list)  # (file, caption, png)
    notes: list[str] = field(default_factory=list)
    tables: list[tuple[str, list[str], list[list[Any]]]] = field(default_factory=list)
    # (caption, header, rows)

    def add_figure(self, figures_dir: Path, name: str, caption: str, fig: Figure) -> None:
        """Save ``fig`` as ``figures_dir / name`` (PNG) and add it to the chapter's figures."""
        self.figures.append((name, caption, plots.save_png(fig, figures_dir / name)))


def comparison_row(
    quantity: str, thesis_value: float, fusevib_value: float, unit: str, note: str
) -> dict[str, Any]:
    """One ``thesis_comparison`` row with the relative difference (None when the thesis says 0)."""
    relative = None if thesis_value == 0.0 else (fusevib_value - thesis_value) / abs(thesis_value)
    return {
        "quantity": quantity,
        "thesis": float(thesis_value),
        "fusevib": float(fusevib_value),
        "unit": unit,
        "relative_difference": relative,
        "note": note,
    }


def wing_thickness_m(aircraft: AircraftConfig) -> float:
    """Return the wing's solid-section thickness (m): the substrate ``h_b`` the patches sit on.

    The thesis's 20.6961 mm (its Appendix B script), read from the aircraft description.
    """
    solid = aircraft.wing.solid
    if solid is None:
        raise ValidationError("aircraft: its wing has no solid section, so no thickness")
    return solid.thickness
