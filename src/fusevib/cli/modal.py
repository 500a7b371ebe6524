"""``fusevib modal``: natural frequencies, damping ratios and mode shapes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from fusevib.cli.app import app, console
from fusevib.cli.options import (
    AircraftArgument,
    DampingOption,
    ModesOption,
    PresetOption,
    preset,
    read_aircraft_model,
)
from fusevib.core.exceptions import FusevibError
from fusevib.presets import SineReading


@app.command()
def modal(
    aircraft: AircraftArgument = None,
    preset_name: PresetOption = "thesis-3dof",
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    damping_ratio: DampingOption = 0.05,
    n_modes: ModesOption = 12,
) -> None:
    """Natural frequencies, damping ratios and mass-normalised mode shapes.

    With an AIRCRAFT file: the lowest --n-modes modes of its finite-element model, each
    described ("fuselage heave (z)", "wing 1st bending, symmetric", ...); its damping ratio
    is the file's.

    Example: fusevib modal --preset thesis-3dof --json; fusevib modal aircraft.toml --json
    """
    from fusevib.analysis.modal import characteristic_polynomial, modal_analysis

    if aircraft is not None:
        _aircraft_modes(aircraft, n_modes, as_json)
        return
    chosen = preset(preset_name, damping_ratio, SineReading.EQUATIONS)
    result = modal_analysis(chosen.model)
    payload = {
        "preset": chosen.name,
        "dof_labels": list(result.dof_labels),
        "dof_units": list(chosen.model.dof_units),
        "natural_frequencies_hz": result.natural_frequencies_hz.tolist(),
        "natural_frequencies_rad_s": result.natural_frequencies_rad_s.tolist(),
        "damped_frequencies_hz": result.damped_frequencies_hz.tolist(),
        "damping_ratios": result.damping_ratios.tolist(),
        "mode_shapes": result.mode_shapes.tolist(),
        "mode_shape_normalisation": "mass (X^T M X = I), largest component positive",
        "classically_damped": result.classically_damped,
        "characteristic_polynomial": {
            "variable": "lambda = omega^2 (rad^2/s^2)",
            "coefficients_highest_first": characteristic_polynomial(chosen.model).tolist(),
        },
    }
    if as_json:
        typer.echo(json.dumps(payload, indent=2))
        return
    table = Table(title=f"Modes of {chosen.name}")
    for column in (
        "mode",
        "f (Hz)",
        "f_d (Hz)",
        "zeta",
        *(f"shape {d}" for d in result.dof_labels),
    ):
        table.add_column(column, justify="right")
    for r in range(result.n_modes):
        table.add_row(
            str(r + 1),
            f"{result.natural_frequencies_hz[r]:.4f}",
            f"{result.damped_frequencies_hz[r]:.4f}",
            f"{result.damping_ratios[r]:.4f}",
            *(f"{v:+.4f}" for v in result.mode_shapes[:, r]),
        )
    console().print(table)


def _aircraft_modes(path: Path, n_modes: int, as_json: bool) -> None:
    from fusevib.analysis.modal import modal_analysis
    from fusevib.structure.fe.aircraft_model import describe_modes

    model = read_aircraft_model(path)
    config, structural = model.config, model.structural
    if not 1 <= n_modes < structural.n_dof:
        raise FusevibError(f"--n-modes: expected 1 to {structural.n_dof - 1}, got {n_modes}")
    result = modal_analysis(structural, n_modes=n_modes)
    names = describe_modes(model, result.mode_shapes, result.natural_frequencies_hz)
    omega = result.natural_frequencies_rad_s
    payload = {
        "aircraft": path.name,
        "supports": config.supports.kind.value,
        "n_dof": structural.n_dof,
        "dof_labels": list(structural.dof_labels),
        "dof_units": list(structural.dof_units),
        "natural_frequencies_hz": result.natural_frequencies_hz.tolist(),
        "natural_frequencies_rad_s": omega.tolist(),
        "damped_frequencies_hz": (config.damped_frequencies(omega) / (2.0 * np.pi)).tolist(),
        "damping_ratios": config.damping_ratios(omega).tolist(),
        "mode_descriptions": list(names),
        "mode_shapes": result.mode_shapes.tolist(),
        "mode_shape_normalisation": "mass (X^T M X = I), largest component positive",
    }
    if as_json:
        typer.echo(json.dumps(payload, indent=2))
        return
    table = Table(title=f"Modes of {path.name} ({config.supports.kind.value} supports)")
    table.add_column("mode", justify="right")
    table.add_column("f (Hz)", justify="right")
    table.add_column("description")
    for r, name in enumerate(names):
        table.add_row(str(r + 1), f"{result.natural_frequencies_hz[r]:.3f}", name)
    console().print(table)
