"""``fusevib gust turbulence`` and ``gust discrete``: disturbances as time series."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from fusevib.cli.app import app
from fusevib.cli.options import flag_names
from fusevib.loads.gusts import GustDirection
from fusevib.loads.turbulence import Severity, Specification, SpectrumModel

gust_app = typer.Typer(
    name="gust",
    help="Atmospheric disturbances as time series: turbulence and discrete gusts.",
    no_args_is_help=True,
)
app.add_typer(gust_app, name="gust")


GustOut = Annotated[Path, typer.Option("--out", help="CSV file to write.")]
GustDuration = Annotated[float, typer.Option("--duration", help="Record length (s).")]
GustDt = Annotated[float, typer.Option("--dt", help="Sample time (s).")]
GustAirspeed = Annotated[float, typer.Option("--airspeed", help="True airspeed (m/s).")]


@gust_app.command("turbulence")
def gust_turbulence(
    out: GustOut,
    altitude: Annotated[
        float, typer.Option("--altitude", help="Height above ground (m), 3 to 304.8.")
    ],
    airspeed: GustAirspeed,
    duration: GustDuration,
    dt: GustDt,
    model: Annotated[
        SpectrumModel, typer.Option("--model", help="Spectrum shape.")
    ] = SpectrumModel.DRYDEN,
    severity: Annotated[
        Severity, typer.Option("--severity", help="light, moderate or severe.")
    ] = Severity.MODERATE,
    seed: Annotated[int, typer.Option("--seed", help="Random seed (non-negative).")] = 0,
    wingspan: Annotated[
        float, typer.Option("--wingspan", help="Wing span (m) for p, q, r; thesis UAV 3.65 m.")
    ] = 3.65,
    specification: Annotated[
        Specification, typer.Option("--spec", help="Document conventions.")
    ] = Specification.MIL_F_8785C,
) -> None:
    """Low-altitude Dryden or von Karman turbulence (MIL-F-8785C): time, u, v, w, p, q, r.

    u, v, w (m/s) are along the body axes (forward, right, down); p, q, r (rad/s).

    Example: fusevib gust turbulence --model dryden --altitude 100 --airspeed 25
    --severity moderate --duration 60 --dt 0.01 --seed 1 --out turb.csv
    """
    from fusevib.io import check_writable, write_signals_csv
    from fusevib.loads.turbulence import generate, low_altitude_field

    target = check_writable(out, "--out")
    field = low_altitude_field(
        altitude,
        airspeed,
        severity,
        wingspan_m=wingspan,
        model=model,
        specification=specification,
    )
    with flag_names(dt="--dt", duration="--duration", columns="--dt", seed="--seed"):
        write_signals_csv(target, generate(field, duration_s=duration, dt=dt, seed=seed))


@gust_app.command("discrete")
def gust_discrete(
    out: GustOut,
    gradient_length: Annotated[
        float, typer.Option("--gradient-length", help="Gust gradient H (m); the gust is 2 H long.")
    ],
    airspeed: GustAirspeed,
    duration: GustDuration,
    dt: GustDt,
    amplitude: Annotated[
        float | None,
        typer.Option(
            "--amplitude", help="Peak gust speed (m/s TAS); default: CS 25.341 design value."
        ),
    ] = None,
    altitude: Annotated[
        float, typer.Option("--altitude", help="Altitude (m) for the design value.")
    ] = 0.0,
    alleviation: Annotated[
        float, typer.Option("--alleviation", help="Flight-profile alleviation factor F_g.")
    ] = 1.0,
    start: Annotated[float, typer.Option("--start", help="Time the gust is entered (s).")] = 0.0,
    direction: Annotated[
        GustDirection, typer.Option("--direction", help="Up- or down-gust.")
    ] = GustDirection.UP,
) -> None:
    """Generate a 1 - cos gust (CS/FAR 25.341 form): time, w (m/s, body axes, positive down).

    Example: fusevib gust discrete --gradient-length 20 --airspeed 25 --duration 5 --dt 0.01 --start 1 --out gust.csv
    """
    from fusevib.io import check_writable, write_signals_csv
    from fusevib.loads.gusts import one_minus_cosine_gust

    target = check_writable(out, "--out")
    with flag_names(dt="--dt", duration="--duration", columns="--dt"):
        gust = one_minus_cosine_gust(
            gradient_length,
            airspeed,
            duration_s=duration,
            dt=dt,
            amplitude_m_s=amplitude,
            altitude_m=altitude,
            alleviation=alleviation,
            start_s=start,
            direction=direction,
        )
        write_signals_csv(target, gust)
