"""Design and vehicle files out: complete TOML, every quantity with its unit."""

from __future__ import annotations

import tomli_w
from pydantic import TypeAdapter

from ..inputs import design_to_dict
from ..model.design import Design
from ..model.vehicle import Vehicle

__all__ = ["design_to_toml", "vehicle_to_toml"]


def design_to_toml(design: Design) -> str:
    """The full design as TOML, every quantity written with its unit.

    Parameters
    ----------
    design : the design

    Returns
    -------
    text : the TOML text (``components`` and ``settlement`` only where the design has
        them)
    """
    data = design_to_dict(design)
    top = {k: data[k] for k in ("name", "description", "boundary_seats", "gravity", "rail")}
    top["sections"] = data["sections"]
    top["components"] = data["components"]
    if not top["components"]:
        del top["components"]
    if data.get("settlement") is not None:
        top["settlement"] = data["settlement"]
    return tomli_w.dumps(top)


def vehicle_to_toml(vehicle: Vehicle) -> str:
    """The full vehicle as TOML, every quantity written with its unit.

    Parameters
    ----------
    vehicle : the vehicle

    Returns
    -------
    text : the TOML text, which :func:`~tracktransition.inputs.load_vehicle` reads back
    """
    data = TypeAdapter(Vehicle).dump_python(vehicle, mode="json")
    return tomli_w.dumps({k: v for k, v in data.items() if v is not None})
