"""``fusevib fly``: the aircraft through turbulence or a gust, recorded as a NetCDF file."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from fusevib.cli.app import app, console
from fusevib.cli.options import file_argument, flag_names
from fusevib.core.exceptions import FusevibError
from fusevib.loads.turbulence import Severity, SpectrumModel


@app.command()
def fly(
    aircraft: Annotated[
        Path,
        typer.Argument(
            help="Aircraft TOML (write one with 'fusevib init aircraft').", show_default=False
        ),
    ],
    out: Annotated[Path, typer.Option("--out", help="Flight record to write (.nc, NetCDF-3).")],
    turbulence: Annotated[
        Severity | None,
        typer.Option("--turbulence", help="Fly through turbulence of this severity."),
    ] = None,
    gust: Annotated[
        float | None,
        typer.Option("--gust", help="Or through a 1 - cos gust of this gradient H (m)."),
    ] = None,
    duration: Annotated[float, typer.Option("--duration", help="Record length (s).")] = 60.0,
    dt: Annotated[float, typer.Option("--dt", help="Sample time (s).")] = 0.005,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the turbulence.")] = 0,
    layout: Annotated[
        Path | None,
        typer.Option(
            "--layout",
            help="Patch layout TOML for each wing; default one patch per wing element.",
        ),
    ] = None,
    airspeed: Annotated[float, typer.Option("--airspeed", help="True airspeed (m/s).")] = 25.0,
    altitude: Annotated[float, typer.Option("--altitude", help="Height above ground (m).")] = 100.0,
    spectrum: Annotated[
        SpectrumModel, typer.Option("--spectrum", help="Turbulence spectrum shape.")
    ] = SpectrumModel.DRYDEN,
    gust_start: Annotated[
        float, typer.Option("--gust-start", help="Time the gust is entered (s).")
    ] = 1.0,
    high_pass: Annotated[
        float | None,
        typer.Option(
            "--high-pass",
            help="Charge amplifier's high-pass time constant (s); 0 for none.",
        ),
    ] = 10.0,
    snr_db: Annotated[
        float, typer.Option("--snr-db", help="Sensor noise, dB below the voltages.")
    ] = 40.0,
    n_modes: Annotated[int, typer.Option("--n-modes", help="Modes of the FE aircraft.")] = 40,
    json_output: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
) -> None:
    """Fly the aircraft through turbulence or a gust: patch voltages, fuselage, loads, gust.

    The record (a NetCDF-3 file: one variable per channel along 'time', each with its units
    and its group) holds the recorded patch voltages V_R<i>, V_L<i> (V), the fuselage's x, y,
    z (m) and rx, ry, rz (rad), the nodal lift F_R<k>, F_L<k> (N), the open-circuit voltages
    Voc_R<i>, Voc_L<i> (V) and the gust (m/s, rad/s). 'fusevib predictor fit' and 'fusevib
    identify' read it as data.

    Example: fusevib fly aircraft.toml --turbulence moderate --duration 120 --seed 1 --out flight.nc
    """
    from fusevib.io import check_writable
    from fusevib.io.aircraft_file import read_aircraft
    from fusevib.io.layout_file import read_layout
    from fusevib.loads.disturbance import DiscreteGust, Turbulence
    from fusevib.scenario import Flight
    from fusevib.sensing.electronics import MeasurementChain

    target = check_writable(out, "--out", inputs=[p for p in (aircraft, layout) if p is not None])
    if target.suffix.lower() != ".nc":
        raise FusevibError(f"--out: expected a .nc file name, got {target.name!r}")
    if (turbulence is None) == (gust is None):
        raise FusevibError("--turbulence, --gust: expected exactly one of them")
    with file_argument("AIRCRAFT"):
        config = read_aircraft(aircraft)
    patches = None
    if layout is not None:
        with file_argument("--layout"):
            patches = read_layout(layout)
    names = {
        "airspeed_m_s": "--airspeed",
        "altitude_m": "--altitude",
        "n_modes": "--n-modes",
        "duration_s": "--duration",
        "dt": "--dt",
        "time_constant_s": "--high-pass",
        "snr_db": "--snr-db",
        "gradient_length_m": "--gust",
        "start_s": "--gust-start",
        "seed": "--seed",
        "altitude": "--altitude",
        "layout": "--layout",
    }
    with flag_names(**names):
        chain = MeasurementChain(time_constant_s=high_pass or None, snr_db=snr_db)
        flight = Flight(
            config,
            patches,
            chain,
            airspeed_m_s=airspeed,
            altitude_m=altitude,
            n_modes=n_modes,
        )
        disturbance = (
            Turbulence(turbulence, spectrum)
            if turbulence is not None
            else DiscreteGust(float(gust or 0.0), start_s=gust_start)
        )
        record = flight.fly(disturbance, duration_s=duration, dt=dt, seed=seed)
    record.write(target)
    rms = {
        name: float((record.fuselage.channel(name) ** 2).mean() ** 0.5)
        for name in record.fuselage.names
    }
    summary = {
        "out": str(target),
        "n_samples": record.n_samples,
        "dt_s": record.dt,
        "sensors": list(record.sensors.names),
        "fuselage_rms": rms,
        **record.attributes,
    }
    if json_output:
        typer.echo(json.dumps(summary))
        return
    console().print(
        f"{record.n_samples} samples every {record.dt:g} s, {record.sensors.n_channels} patches "
        f"-> {target}; fuselage RMS: "
        + ", ".join(
            f"{k} {v:.3g} {u}" for (k, v), u in zip(rms.items(), record.fuselage.units, strict=True)
        )
    )
