"""Thesis Chapter 5's static cases: both wings' deflection rebuilt from 30 patches each.

The thesis loads the wings of its aircraft model (forces on the bottom faces) and compares the
"measured" (FE) deflection with the one rebuilt from the patches (Figs. 49-52):

- fuselage fixed: 50 N on the right wing, 75 N on the left;
- fuselage on the elastic supports: 50 N on the right wing, 100 N on the left.

Here each force is spread uniformly along its wing (consistent nodal loads), the FE model is
solved statically, the patch voltages are read from its slopes
(:func:`fusevib.sensing.piezo.wing_patch_voltages`, the ideal open-circuit voltages right after
the load is applied: PVDF behind an amplifier forgets a held strain, see Chapter 4) and the
deflection is rebuilt with the ``curvature`` method. With the fuselage fixed the wings are
cantilevers (``boundary = cantilever``). On the elastic supports the fuselage heaves and rolls
under the loads; the patches see only the wings' curvature, so the deflection is rebuilt
relative to each wing's root tangent (``root-frame``) and compared with the FE deflection in
the same frame; the rigid motion they cannot see is reported next to it.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.analysis.aircraft_response import static_response
from fusevib.io.aircraft_file import default_aircraft
from fusevib.io.tables import write_columns_csv
from fusevib.report import plots
from fusevib.report.chapter_result import ChapterResult, wing_thickness_m
from fusevib.sensing.piezo import PatchLayout, wing_patch_voltages
from fusevib.sensing.reconstruction import Boundary, reconstruct
from fusevib.structure.aircraft import SupportKind
from fusevib.structure.fe.aircraft_model import build_aircraft, uniform_wing_load
from fusevib.structure.fe.wing_fields import WingQuantity, WingSide, wing_field

CASES = (  # (metrics key, supports, right wing N, left wing N, figure stem)
    ("fixed_50n_75n", SupportKind.FIXED, 50.0, 75.0, "ch5_static_fixed"),
    ("elastic_50n_100n", SupportKind.ELASTIC, 50.0, 100.0, "ch5_static_elastic"),
)
#: How each case's supports are named in its title.
SUPPORT_NAMES = {SupportKind.FIXED: "fuselage fixed", SupportKind.ELASTIC: "elastic supports"}


def case_title(kind: SupportKind, right_n: float, left_n: float) -> str:
    """Return a static case's title from its supports and its loads on the right and left wing (N)."""
    return f"{SUPPORT_NAMES[kind]}, {right_n:g} N / {left_n:g} N"


def run_static_cases(figures_dir: Path, result: ChapterResult) -> dict[str, dict[str, Any]]:
    """Run the two cases of the module docstring: figures, data and errors."""
    metrics: dict[str, dict[str, Any]] = {}
    base = default_aircraft()
    for key, kind, right_n, left_n, stem in CASES:
        title = case_title(kind, right_n, left_n)
        config = dataclasses.replace(base, supports=dataclasses.replace(base.supports, kind=kind))
        aircraft = build_aircraft(config)
        layout = PatchLayout.uniform(
            0.0, config.wing.semi_span, config.wing.n_elements, h_b=wing_thickness_m(config)
        )
        x = layout.boundaries
        # Forces on the bottom faces, pushing up, as in the thesis.
        force = uniform_wing_load(aircraft, "R", right_n) + uniform_wing_load(aircraft, "L", left_n)
        displacement = static_response(aircraft, force)
        boundary = Boundary.CANTILEVER if kind is SupportKind.FIXED else Boundary.ROOT_FRAME
        case: dict[str, Any] = {"title": title, "loads_n": {"right": right_n, "left": left_n}}
        curves = []
        columns = [x]
        header = ["y_m"]
        for side, label in ((WingSide.RIGHT, "right"), (WingSide.LEFT, "left")):
            w = wing_field(aircraft, side, x, WingQuantity.DEFLECTION) @ displacement
            root_w = float((wing_field(aircraft, side, [0.0]) @ displacement)[0])
            root_slope = float(
                (wing_field(aircraft, side, [0.0], WingQuantity.SLOPE) @ displacement)[0]
            )
            relative = w - root_w - root_slope * x  # in the root frame
            voltages = wing_patch_voltages(aircraft, side, layout) @ displacement
            rebuilt = reconstruct(voltages[None, :], layout, boundary=boundary).deflection[0]
            scale = float(np.max(np.abs(relative)))
            case[label] = {
                "fe_tip_deflection_m": float(w[-1]),
                "fe_tip_deflection_root_frame_m": float(relative[-1]),
                "rebuilt_tip_deflection_m": float(rebuilt[-1]),
                "max_error_relative": float(np.max(np.abs(rebuilt - relative)) / scale),
                "root_deflection_m": root_w,
                "root_slope_rad": root_slope,
            }
            curves += [
                (f"{label} wing, FE (mm)", relative * 1e3, "-"),
                (
                    f"{label} wing, rebuilt from {layout.n_patches} patches (mm)",
                    rebuilt * 1e3,
                    "--",
                ),
            ]
            columns += [w, relative, rebuilt]
            header += [f"{label}_w_fe_m", f"{label}_w_fe_root_frame_m", f"{label}_w_rebuilt_m"]
        frame = "" if kind is SupportKind.FIXED else ", relative to each root tangent"
        fig = plots.time_comparison(
            x,
            curves,
            title=f"Static wing deflection, {title}{frame}",
            ylabel="mm",
            xlabel="distance from the wing root (m)",
        )
        result.add_figure(
            figures_dir,
            f"{stem}.png",
            f"Both wings' deflection, {title}: FE model and rebuilt from {layout.n_patches} "
            "patches per wing (thesis Figs. 49-52).",
            fig,
        )
        write_columns_csv(figures_dir / f"{stem}.csv", header, np.column_stack(columns))
        metrics[key] = case
    return metrics
