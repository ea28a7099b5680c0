"""Design files out: the complete design as TOML, every quantity with its unit."""

from __future__ import annotations

import tomli_w

from ..inputs import design_to_dict
from ..model.design import Design

__all__ = ["design_to_toml"]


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
