"""``fusevib flutter``: flutter and divergence speeds of an aircraft's wing."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from fusevib.aero.strip import LiftModel
from fusevib.cli.app import app, console
from fusevib.cli.options import file_argument, flag_names
from fusevib.core.exceptions import FusevibError

_SPEEDS = re.compile(r"\s*([^:\s]+)\s*:\s*([^:\s]+)\s*:\s*([^:\s]+)\s*")
#: Most speeds a sweep takes: far above any useful sweep, below a typo's memory bill.
MAX_SPEEDS = 10_000


def parse_speeds(text: str) -> tuple[float, float, int]:
    """``START:STOP:N`` (m/s, m/s, count) from ``--speeds``, or a clean error naming it."""
    expected = "START:STOP:N, airspeeds in m/s with 0 < START < STOP and N >= 2 (e.g. 50:200:31)"
    match = _SPEEDS.fullmatch(text)
    if match is None:
        raise FusevibError(f"--speeds: expected {expected}, got {text!r:.60}")
    try:
        start, stop = float(match.group(1)), float(match.group(2))
        count = int(match.group(3))
    except ValueError:
        raise FusevibError(f"--speeds: expected {expected}, got {text!r:.60}") from None
    finite = math.isfinite(start) and math.isfinite(stop)
    if not (finite and 0.0 < start < stop and 2 <= count <= MAX_SPEEDS):
        raise FusevibError(f"--speeds: expected {expected} and N <= {MAX_SPEEDS}, got {text!r:.60}")
    return start, stop, count


@app.command()
def flutter(
    aircraft: Annotated[
        Path,
        typer.Argument(
            help="Aircraft TOML with beam wings (write one with 'fusevib init aircraft'; "
            "goland.toml from 'fusevib init example-data' is the Goland wing).",
            show_default=False,
        ),
    ],
    speeds: Annotated[
        str,
        typer.Option(
            "--speeds", help="Airspeed sweep START:STOP:N (m/s, N equally spaced speeds)."
        ),
    ],
    density: Annotated[
        float | None,
        typer.Option(
            "--density",
            help="Air density (kg/m^3); default ISA sea level, 1.225, or the [flight] table's.",
        ),
    ] = None,
    altitude: Annotated[
        float | None,
        typer.Option("--altitude", help="ISA altitude (m, 0 to 20000), instead of --density."),
    ] = None,
    n_modes: Annotated[
        int,
        typer.Option("--n-modes", help="Lowest structural modes to keep (elastic ones in flight)."),
    ] = 8,
    lift: Annotated[
        LiftModel,
        typer.Option("--lift", help="Circulatory lift: Wagner's lag (R. T. Jones) or at once."),
    ] = LiftModel.WAGNER,
    json_output: Annotated[
        bool, typer.Option("--json", help="Print the flutter and divergence points as JSON.")
    ] = False,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", help="CSV to write: speed_m_s, then f<r>_hz and zeta<r> of every mode."
        ),
    ] = None,
) -> None:
    """Flutter and divergence of the wings by the p method (strip theory, Wagner lift).

    A flying aircraft ([supports] kind = "flight") is re-trimmed at each speed, its six
    rigid-body modes fly free, and --n-modes elastic modes are tracked; its air density is
    that of its [flight] table unless --density or --altitude is given.

    Sweeps the airspeed, tracks every structural mode's frequency and damping ratio (V-f and
    V-g), and prints {"flutter_speed_m_s": ..., "flutter_frequency_hz": ...,
    "divergence_speed_m_s": ...} with --json (null where none is in the range).

    Example: fusevib flutter goland.toml --speeds 100:160:13 --json
    """
    import numpy as np

    from fusevib.flight.atmosphere import isa
    from fusevib.flight.flutter import aircraft_flutter_sweep
    from fusevib.io import check_writable
    from fusevib.io.aircraft_file import read_aircraft
    from fusevib.io.tables import write_columns_csv

    target = check_writable(out, "--out", inputs=[aircraft]) if out is not None else None
    start, stop, count = parse_speeds(speeds)
    if density is not None and altitude is not None:
        raise FusevibError("--density: give either --density or --altitude, not both")
    with flag_names(altitude_m="--altitude", air_density_kg_m3="--density", n_modes="--n-modes"):
        rho = density if altitude is None else isa(altitude).density_kg_m3
        with file_argument("AIRCRAFT"):
            config = read_aircraft(aircraft)
        result = aircraft_flutter_sweep(
            config,
            np.linspace(start, stop, count),
            n_modes=n_modes,
            lift=lift,
            air_density_kg_m3=rho,
        )
    rho = result.air_density
    n_tracked = result.eigenvalues.shape[1]
    summary = result.summary()
    if target is not None:
        header = ["speed_m_s"]
        columns = [result.speeds_m_s[:, None]]
        for r in range(n_tracked):
            header += [f"f{r + 1}_hz", f"zeta{r + 1}"]
            columns += [result.frequencies_hz[:, r : r + 1], result.damping_ratios[:, r : r + 1]]
        write_columns_csv(target, header, np.hstack(columns))
    if json_output:
        typer.echo(json.dumps(summary))
        return
    table = Table(
        title=f"flutter of {aircraft.name}: {start:g} to {stop:g} m/s, rho {rho:.4g} kg/m^3"
    )
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for key, label in (
        ("flutter_speed_m_s", "flutter speed (m/s)"),
        ("flutter_frequency_hz", "flutter frequency (Hz)"),
        ("divergence_speed_m_s", "divergence speed (m/s)"),
    ):
        value = summary[key]
        table.add_row(label, "none in range" if value is None else f"{value:.4g}")
    frequencies, ratios = result.frequencies_hz, result.damping_ratios
    for r in range(n_tracked):
        table.add_row(
            f"mode {r + 1}: f (Hz), zeta at {start:g} / {stop:g} m/s",
            f"{frequencies[0, r]:.4g}, {ratios[0, r]:.3g} / {frequencies[-1, r]:.4g}, "
            f"{ratios[-1, r]:.3g}",
        )
    console().print(table)
