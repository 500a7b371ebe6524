"""``fusevib shape``: the deflection at the patch boundaries from PVDF patch voltages."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from fusevib.cli.app import app
from fusevib.cli.options import file_argument, flag_names
from fusevib.core.exceptions import FusevibError
from fusevib.sensing.reconstruction import Boundary
from fusevib.sensing.reconstruction import Method as ReconstructionMethod


@app.command()
def shape(
    voltages: Annotated[
        Path,
        typer.Argument(
            help="CSV: a header row, an optional 'time' column, one column per patch (V)."
        ),
    ],
    layout: Annotated[Path, typer.Option("--layout", help="Patch layout (TOML).")],
    boundary: Annotated[
        Boundary, typer.Option("--boundary", help="Boundary conditions of the deflection.")
    ],
    method: Annotated[
        ReconstructionMethod,
        typer.Option(
            "--method",
            help="curvature (right), modal (least-squares fit of uniform-beam modes) or "
            "thesis (Eq. 4.6 as printed).",
        ),
    ] = ReconstructionMethod.CURVATURE,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="CSV of the deflection (m) at the patch boundaries."),
    ] = None,
    json_output: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    n_modes: Annotated[
        int,
        typer.Option(
            "--n-modes",
            help="modal only: uniform-beam modes fitted (at most the number of patches).",
        ),
    ] = 8,
    correction: Annotated[
        float | None,
        typer.Option(
            "--thesis-correction",
            help="thesis only, on its 30-patch layout: apply its Appendix B correction factor "
            "with this divisor (the source's value is illegible; 1 is its legible lines).",
        ),
    ] = None,
) -> None:
    """Rebuild the deflection at the patch boundaries from PVDF patch voltages.

    Output rows are samples; columns are the boundaries x_0 .. x_n (named w@<x>).
    With --json: {"x": [...], "deflection": [[...], ...]}.

    Example: fusevib shape voltages.csv --layout layout.toml --boundary cantilever --json
    """
    from fusevib.io import check_writable, write_columns_csv
    from fusevib.io.data import read_signals
    from fusevib.io.layout_file import read_layout
    from fusevib.sensing.reconstruction import reconstruct

    target = None if out is None else check_writable(out, "--out", inputs=(voltages, layout))
    with file_argument("--layout"):
        patches = read_layout(layout)
    with file_argument("VOLTAGES"):
        record = read_signals(voltages, require_time=False, require_uniform=False)
    if record.n_channels != patches.n_patches:
        raise FusevibError(
            f"VOLTAGES: expected {patches.n_patches} voltage columns (one per patch in "
            f"{layout.name}), got {record.n_channels}"
        )
    basis = None
    if method is ReconstructionMethod.MODAL:
        from fusevib.sensing.mode_basis import ModeBasis

        if not 1 <= n_modes <= patches.n_patches:
            raise FusevibError(
                f"--n-modes: expected 1 to {patches.n_patches} (the number of patches), "
                f"got {n_modes}"
            )
        if not patches.contiguous:
            raise FusevibError("--method modal: expected contiguous patches in the layout")
        clamped = 2 if boundary is Boundary.CLAMPED_CLAMPED else 1
        basis = ModeBasis.uniform_beam(patches, clamped, n_modes)
    fix = None
    if correction is not None:
        from fusevib.sensing.reconstruction import ThesisCorrection

        if method is not ReconstructionMethod.THESIS:
            raise FusevibError("--thesis-correction: only with --method thesis")
        fix = ThesisCorrection(divisor=correction)
    with flag_names(correction="--thesis-correction", boundary="--boundary"):
        result = reconstruct(
            record.values, patches, boundary=boundary, method=method, modes=basis, correction=fix
        )
    if target is not None:
        header = [f"w@{x:.6g}" for x in result.x]
        write_columns_csv(target, header, result.deflection)
    if json_output or target is None:
        typer.echo(json.dumps({"x": result.x.tolist(), "deflection": result.deflection.tolist()}))
