"""``fusevib init aircraft``: write a default input file to start from."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from fusevib.cli.app import app
from fusevib.core.exceptions import FusevibError

init_app = typer.Typer(
    name="init", help="Write a default input file to start from.", no_args_is_help=True
)
app.add_typer(init_app, name="init")


@init_app.command("aircraft")
def init_aircraft(
    out: Annotated[Path, typer.Option("--out", help="TOML file to write.")],
) -> None:
    """Write the default aircraft (the thesis's UAV), with a comment on every key and its unit.

    Example: fusevib init aircraft --out aircraft.toml
    """
    from fusevib.io import atomic_write_text, check_writable
    from fusevib.io.aircraft_file import DEFAULT_TOML

    target = check_writable(out, "--out")
    if target.exists():
        raise FusevibError(f"--out: {str(target)!r} exists; remove it or choose another name")
    atomic_write_text(target, DEFAULT_TOML)
