"""Commands on the built-in catalogue: designs, vehicles, show."""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from .. import api
from ..io.files import design_to_toml
from .app import app, out_console, table


@app.command()
def designs() -> None:
    """List the built-in designs."""
    t = table("name", "description", box=None)
    for n in api.designs():
        t.add_row(n, api.load_design(n).description)
    out_console.print(t)


@app.command()
def vehicles() -> None:
    """List the built-in vehicles."""
    t = table("name", "kind", "static wheel load [kN]", "description", box=None)
    for n in api.vehicles():
        v = api.load_vehicle(n)
        t.add_row(n, v.kind, f"{v.wheel_load() / 1e3:.1f}", v.description)
    out_console.print(t)


@app.command()
def show(name: Annotated[str, typer.Argument(help="catalogue design name or TOML file")]) -> None:
    """Print a design as a complete TOML file, to copy and edit."""
    sys.stdout.write(design_to_toml(api.load_design(name)))
